# Layering guards, checked at configure time over the whole link closure of a target (its direct links,
# theirs, and so on through INTERFACE_LINK_LIBRARIES), so that a dependency cannot slip in through a helper
# library.

# _tandem_link_closure(TARGET OUT): every library TARGET links, directly or transitively.
function(_tandem_link_closure target out)
  set(seen "")
  set(todo "${target}")
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET "${t}")
      continue()
    endif()
    get_target_property(kind "${t}" TYPE)
    set(links "")
    if(NOT kind STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct "${t}" LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(iface "${t}" INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND links ${iface})
    endif()
    foreach(l IN LISTS links)
      # Generator expressions such as $<LINK_ONLY:x> wrap a plain name.
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
      if(l AND NOT l IN_LIST seen)
        list(APPEND seen "${l}")
        list(APPEND todo "${l}")
      endif()
    endforeach()
  endwhile()
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

# tandem_require_links_only(TARGET ALLOWED...): fail the configure step if TARGET's link closure holds anything
# that is not in ALLOWED (target names, or regular expressions matched against whole names).
function(tandem_require_links_only target)
  _tandem_link_closure("${target}" closure)
  foreach(l IN LISTS closure)
    set(ok FALSE)
    foreach(a IN LISTS ARGN)
      if(l MATCHES "^(${a})$")
        set(ok TRUE)
      endif()
    endforeach()
    if(NOT ok)
      message(FATAL_ERROR "${target} must link only ${ARGN}; its link closure holds '${l}' (${closure})")
    endif()
  endforeach()
endfunction()

# tandem_forbid_links(TARGET FORBIDDEN...): fail if TARGET's link closure holds any of FORBIDDEN.
function(tandem_forbid_links target)
  _tandem_link_closure("${target}" closure)
  foreach(f IN LISTS ARGN)
    foreach(l IN LISTS closure)
      if(l MATCHES "^(${f})$")
        message(FATAL_ERROR "${target} must not link '${l}' (directly or through another library)")
      endif()
    endforeach()
  endforeach()
endfunction()

# tandem_forbid_links_except(TARGET PATTERN ALLOWED...): fail if TARGET's link closure holds a library whose whole
# name matches PATTERN and is not one of ALLOWED. With PATTERN "tandem_.*" and the common libraries as ALLOWED, a
# common library can reach no project library outside common/, whatever a new process library is called.
function(tandem_forbid_links_except target pattern)
  _tandem_link_closure("${target}" closure)
  foreach(l IN LISTS closure)
    if(l MATCHES "^(${pattern})$" AND NOT l IN_LIST ARGN)
      message(FATAL_ERROR "${target} must not link '${l}' (directly or through another library): a common/ library "
                          "may reach only ${ARGN} of the project's libraries")
    endif()
  endforeach()
endfunction()
