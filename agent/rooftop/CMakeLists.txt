# agent/rooftop: the rooftop (Canabalt) agent plugin, build/lib/libsaccade_agent_rooftop.so.
saccade_add_agent_plugin(rooftop RooftopAgent.cpp)
target_compile_definitions(saccade_agent_rooftop PRIVATE SACCADE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
