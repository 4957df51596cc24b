# Pure logic (links tandem_core only): used by the in-process runner and by the DDS node (node.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/TandemProcess.cmake)
tandem_process_folder(tandem_base_logic SOURCES src/base_model.cpp)
