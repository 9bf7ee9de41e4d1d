# Issue 21, part 3: `cmake --install BUILD_DIR --prefix TMP` gives a demcal that runs from
# TMP/bin (by its path and by the PATH, as the README's "Using it" types it), with the example
# studies, the docs and the Python example under TMP/share/doc/demcal, and the installed
# binary accepts the installed example study. Run by ctest (tests/CMakeLists.txt):
#   cmake -DBUILD_DIR=... -DVERSION=... -P tests/install/install_test.cmake
foreach(var BUILD_DIR VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: pass -D${var}=...")
  endif()
endforeach()

if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp /tmp)
endif()
string(RANDOM LENGTH 10 ALPHABET abcdefghijklmnopqrstuvwxyz0123456789 suffix)
set(prefix "${tmp}/demcal-install-test-${suffix}")
file(REMOVE_RECURSE "${prefix}")

function(check condition message)
  if(NOT ${condition})
    message(FATAL_ERROR "install test: ${message} (prefix left for inspection: ${prefix})")
  endif()
endfunction()
function(check_contains text part message)
  string(FIND "${text}" "${part}" at)
  if(at EQUAL -1)
    check(FALSE "${message}")
  endif()
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
string(COMPARE EQUAL "${rc}" "0" ok)
check(ok "cmake --install ${BUILD_DIR} --prefix ${prefix} failed (${rc}):\n${out}")

set(demcal "${prefix}/bin/demcal")
check("EXISTS;${demcal}" "no ${demcal}")

# The installed binary by its path.
execute_process(COMMAND "${demcal}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE version ERROR_VARIABLE version)
string(REGEX MATCH "^demcal ${VERSION} \\(commit ([0-9a-f]+(-dirty)?|unknown)\\)" matched "${version}")
string(COMPARE EQUAL "${rc}" "0" ok)
check(ok "${demcal} --version failed (${rc}): ${version}")
check(matched "${demcal} --version printed '${version}', not 'demcal ${VERSION} (commit ...)'")

# And as `demcal` on the PATH, found in the prefix's bin/ (the shell looks it up).
execute_process(COMMAND ${CMAKE_COMMAND} -E env "PATH=${prefix}/bin:/usr/bin:/bin"
                        sh -c "command -v demcal && demcal --version"
                RESULT_VARIABLE rc OUTPUT_VARIABLE on_path ERROR_VARIABLE on_path)
string(COMPARE EQUAL "${rc}" "0" ok)
check(ok "demcal on the PATH failed (${rc}): ${on_path}")
check_contains("${on_path}" "${demcal}\n${version}" "with ${prefix}/bin on the PATH, 'command -v demcal && demcal --version' printed '${on_path}'")

# What lands under share/: the docs (README, its docs/ pages and images), the example studies
# with the schema their "$schema" names, and the Python example of docs/python.md.
set(doc "${prefix}/share/doc/demcal")
foreach(file README.md docs/architecture.md docs/schema.md docs/python.md docs/images/report-sweep.png
             studies/study.schema.json studies/examples/charpy-max-strain-quick.json
             studies/examples/charpy-energy-quick.json examples/python/read_study.py)
  check("EXISTS;${doc}/${file}" "${doc}/${file} was not installed")
endforeach()
file(GLOB installed_studies "${doc}/studies/examples/*.json")
list(LENGTH installed_studies n)
check("n;GREATER;5" "only ${n} example studies under ${doc}/studies/examples")

# The installed binary accepts the installed example study (validated and expanded, nothing
# run: --dry-run writes no database).
execute_process(COMMAND "${demcal}" submit --dry-run "${doc}/studies/examples/charpy-max-strain-quick.json"
                WORKING_DIRECTORY "${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
string(COMPARE EQUAL "${rc}" "0" ok)
check(ok "the installed demcal refused the installed charpy-max-strain-quick.json (${rc}): ${out}")
check_contains("${out}" "3 point(s); nothing written" "submit --dry-run of the 3-point study printed:\n${out}")

file(REMOVE_RECURSE "${prefix}")
message(STATUS "installed into a temporary prefix: ${version}")
