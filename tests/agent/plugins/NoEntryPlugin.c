/* A shared library that is not a saccade plugin: no saccade_agent_entry. The loader must refuse it. */
int not_an_agent(int x);
int not_an_agent(int x) { return x + 1; }
