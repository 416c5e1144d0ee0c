# Warnings live on a private interface target so that consumers of the installed package never
# inherit them.
add_library(covariant_warnings INTERFACE)
target_compile_options(covariant_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Woverloaded-virtual -Wdouble-promotion)

# covariant_add_library(NAME dir SOURCES ...): a static library with its headers under include/
# (the installed ones are those <covariant/covariant.h> reaches) and the warnings kept private.
function(covariant_add_library name export_name)
  add_library(${name} STATIC ${ARGN})
  add_library(covariant::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} OUTPUT_NAME covariant_${export_name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:covariant_warnings>)
  install(TARGETS ${name} EXPORT covariantTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY COVARIANT_INCLUDE_ROOTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()
