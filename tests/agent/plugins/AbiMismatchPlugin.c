/* A plugin built against a future contract: abi_version 999. The loader must refuse it. */
#include <stddef.h>

#include "saccade/agent.h"

static void* create(const saccade_host* host, uint64_t seed) { (void)host; (void)seed; return NULL; }
static void destroy(void* a) { (void)a; }
static void reset(void* a) { (void)a; }
static int tick(void* a, const saccade_percept* p, saccade_action* o) { (void)a; (void)p; (void)o; return 0; }

static const saccade_agent_api kApi = {999u, sizeof(saccade_agent_api), "future", "rooftop", create, destroy, reset, tick};

SACCADE_AGENT_EXPORT const saccade_agent_api* saccade_agent_entry(void) { return &kApi; }
