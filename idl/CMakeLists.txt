# tandem_idl: C++ types and DDS type supports generated at build time by fastddsgen from idl/*.idl.
# The generated files embed object hashes and differ at every regeneration: they live in the build tree only.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(TANDEM_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${TANDEM_IDL_OUT})  # fastddsgen -d needs an existing folder

file(GLOB TANDEM_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
set(TANDEM_IDL_SOURCES)
foreach(idl IN LISTS TANDEM_IDL_FILES)
  get_filename_component(name ${idl} NAME_WE)
  set(outs ${TANDEM_IDL_OUT}/${name}.h ${TANDEM_IDL_OUT}/${name}.cxx
           ${TANDEM_IDL_OUT}/${name}PubSubTypes.h ${TANDEM_IDL_OUT}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TANDEM_IDL_OUT}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${TANDEM_IDL_OUT} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND TANDEM_IDL_SOURCES ${TANDEM_IDL_OUT}/${name}.cxx ${TANDEM_IDL_OUT}/${name}PubSubTypes.cxx)
endforeach()

add_library(tandem_idl STATIC ${TANDEM_IDL_SOURCES})
# Generated code is not ours to keep warning-clean; consumers see its headers as system headers.
target_compile_options(tandem_idl PRIVATE -w)
target_include_directories(tandem_idl SYSTEM PUBLIC ${TANDEM_IDL_OUT})
target_link_libraries(tandem_idl PUBLIC fastrtps fastcdr)
