# asbuilt_module(NAME dir DEPS ...)
#
# A core module is one folder: its *.cpp files (except *_test.cpp and
# *_fuzz.cpp) form the static library asbuilt_<name>; its *_test.cpp files
# form one GoogleTest executable asbuilt_<name>_tests, registered with ctest
# test by test. New files are picked up on the next build (CONFIGURE_DEPENDS),
# so adding a concept never means editing a shared list. Each *_fuzz.cpp
# becomes a libFuzzer binary fuzz_<stem> when ASBUILT_BUILD_FUZZERS is on.

function(asbuilt_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(ASBUILT_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

function(asbuilt_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS;TEST_DEPS" ${ARGN})
  file(GLOB all_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  set(lib_sources "")
  set(test_sources "")
  set(fuzz_sources "")
  foreach(src IN LISTS all_sources)
    if(src MATCHES "_test\\.cpp$")
      list(APPEND test_sources "${src}")
    elseif(src MATCHES "_fuzz\\.cpp$")
      list(APPEND fuzz_sources "${src}")
    else()
      list(APPEND lib_sources "${src}")
    endif()
  endforeach()

  set(lib asbuilt_${name})
  if(lib_sources)
    add_library(${lib} STATIC ${lib_sources})
    target_include_directories(${lib} PUBLIC "${PROJECT_SOURCE_DIR}")
    target_link_libraries(${lib} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    asbuilt_warnings(${lib})
  else()  # header-only module (or one whose sources are not written yet)
    add_library(${lib} INTERFACE)
    target_include_directories(${lib} INTERFACE "${PROJECT_SOURCE_DIR}")
    target_link_libraries(${lib} INTERFACE ${ARG_DEPS} ${ARG_PRIVATE_DEPS})
  endif()
  add_library(asbuilt::${name} ALIAS ${lib})

  if(ASBUILT_BUILD_TESTS AND test_sources)
    set(tests ${lib}_tests)
    add_executable(${tests} ${test_sources})
    target_link_libraries(${tests} PRIVATE ${lib} ${ARG_TEST_DEPS} asbuilt_test_support GTest::gtest_main GTest::gmock)
    asbuilt_warnings(${tests})
    gtest_discover_tests(${tests} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  endif()

  # foo_fuzz.cpp -> fuzz_foo, a libFuzzer binary (scripts/fuzz builds and runs them).
  if(ASBUILT_BUILD_FUZZERS)
    foreach(src IN LISTS fuzz_sources)
      get_filename_component(stem "${src}" NAME_WE)
      string(REGEX REPLACE "_fuzz$" "" stem "${stem}")
      add_executable(fuzz_${stem} "${src}")
      target_link_libraries(fuzz_${stem} PRIVATE ${lib})
      target_link_options(fuzz_${stem} PRIVATE -fsanitize=fuzzer)
      set_target_properties(fuzz_${stem} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
    endforeach()
  endif()
endfunction()
