# End-user programs built on tandem_core.

# JSON-lines catenary / lumped-mass statics calculator: build/bin/tandem-catenary.
add_executable(tandem-catenary catenary_main.cpp)
target_link_libraries(tandem-catenary PRIVATE tandem_core nlohmann_json::nlohmann_json)
