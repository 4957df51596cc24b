// AddressSanitizer's defaults for the processes that load Fast DDS (compiled into every executable that links
// fastrtps, in builds with TANDEM_SANITIZE=address...; tests/sanitizers/CMakeLists.txt). The run's ASAN_OPTIONS
// (tests/sanitizers/env.sh) come on top; they do not name this flag.
//
// new_delete_type_mismatch=0: Fast DDS 2.9.1 allocates an endpoint's statistics members as a derived type
// (StatisticsReaderImpl: 64 bytes) and deletes them through std::unique_ptr<StatisticsAncillary>, a base without a
// virtual destructor (fastdds/statistics/rtps/StatisticsCommon.hpp, members_): destroying any reader, inside
// libfastrtps (RTPSReader::~RTPSReader), reports "new-delete-type-mismatch: 64 bytes allocated, 56 deallocated". Fixed upstream (eProsima/Fast-DDS#4459, "Add missing virtual
// destructor for StatisticsAncillary"), not in Debian 12's package. The runtime of GCC 12 can suppress by location
// only interceptor and ODR reports, not this one, so the check is off in these processes only: everywhere else
// (unit tests, tandem-sim, tandem-catenary) it stays on, and a delete through a base without a virtual destructor
// in our code is also -Wdelete-non-virtual-dtor (-Wall) at compile time.
extern "C" __attribute__((visibility("default"), used)) const char* __asan_default_options() {
  return "new_delete_type_mismatch=0";
}
