# cmake --install, find_package(Hestia) from another project, and the
# installed binaries away from the build and source trees (install_test.sh).
# In the sanitizer build the installed static libraries are instrumented:
# the consumer is compiled and linked with the same flags.
set(consumer_flags "")
if(HESTIA_SANITIZE STREQUAL "thread")
  set(consumer_flags "-fsanitize=thread")
elseif(HESTIA_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.prefix
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${consumer_flags}")
# It installs what the build made: everything the default target builds.
set_tests_properties(install.prefix PROPERTIES TIMEOUT 300 LABELS install)
