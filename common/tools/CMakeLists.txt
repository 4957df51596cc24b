# Command-line tools built on tandem_core.

# ---- tandem-sim (begin) ------------------------------------------------------------------------------
# In-process reference run: build/bin/tandem-sim.
add_executable(tandem-sim sim_main.cpp)
target_link_libraries(tandem-sim PRIVATE tandem_sim tandem_io)
# ---- tandem-sim (end) --------------------------------------------------------------------------------

# ---- tandem-catenary (begin) -------------------------------------------------------------------------
# JSON-lines catenary / lumped-mass statics calculator: build/bin/tandem-catenary.
add_executable(tandem-catenary catenary_main.cpp)
target_link_libraries(tandem-catenary PRIVATE tandem_core nlohmann_json::nlohmann_json)
# ---- tandem-catenary (end) ---------------------------------------------------------------------------
