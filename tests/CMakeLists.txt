find_package(doctest REQUIRED)
include(doctest)

# doctest's main() and runner, compiled once and linked into every test binary (compiled per
# binary it cost 12 s of CPU each in Release and 50 s under the sanitizers).
add_library(cdbcm_test_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/doctest_main.cpp)
target_link_libraries(cdbcm_test_main PRIVATE cdbcm_dev doctest::doctest)

# One test binary per module folder (tests/<module>/*.test.cpp mirrors include/cdbcm/<module>/),
# every doctest case registered with CTest on its own.
file(GLOB CDBCM_TEST_MODULES LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(module IN LISTS CDBCM_TEST_MODULES)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${module}" OR module STREQUAL "support"
     OR module STREQUAL "consumers"
     OR module STREQUAL "data" OR module STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.test.cpp")
  if(NOT sources)
    continue()
  endif()
  set(target cdbcm_test_${module})
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${target} PRIVATE cdbcm_test_main cdbcm_dev doctest::doctest)
  target_compile_definitions(${target} PRIVATE
    CDBCM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    CDBCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  doctest_discover_tests(${target} TEST_PREFIX "${module}/" PROPERTIES LABELS ${module})
endforeach()

# The solver tests run the parallel sweep order on 1 and 2 OpenMP threads when OpenMP is found;
# every other test binary builds without it, which keeps the serial build path checked.
if(TARGET cdbcm_test_solver AND TARGET cdbcm::openmp)
  target_link_libraries(cdbcm_test_solver PRIVATE cdbcm::openmp)
endif()

# The mill program's config layer (apps/cdbcm-mill) is tested here; it reads JSON.
if(TARGET cdbcm_test_mill_app)
  find_package(nlohmann_json 3 REQUIRED)
  target_include_directories(cdbcm_test_mill_app PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  target_link_libraries(cdbcm_test_mill_app PRIVATE nlohmann_json::nlohmann_json)
endif()

add_subdirectory(consumers)

# FC2D end to end: cdbcm-fc2d solves the Siconos suite and writes its impulses, then the
# independent checker (../shared/tools/fc2d_check.py beside the checkout, numpy + scipy)
# recomputes every error.
if(CDBCM_BUILD_APPS)
  file(GLOB CDBCM_FC2D_FILES "${PROJECT_SOURCE_DIR}/tests/data/fc2d/*.dat")
  set(CDBCM_FC2D_SOLUTIONS "${CMAKE_CURRENT_BINARY_DIR}/fc2d_solutions")
  add_test(NAME fc2d/solve_suite
           COMMAND cdbcm-fc2d --solution-out "${CDBCM_FC2D_SOLUTIONS}" ${CDBCM_FC2D_FILES})
  set_tests_properties(fc2d/solve_suite PROPERTIES FIXTURES_SETUP fc2d_solutions LABELS fc2d)
  set(CDBCM_FC2D_CHECKER "${PROJECT_SOURCE_DIR}/../shared/tools/fc2d_check.py" CACHE FILEPATH
      "Independent FC2D solution checker")
  find_program(CDBCM_PYTHON3 NAMES python3 HINTS /usr/bin)
  if(CDBCM_PYTHON3 AND EXISTS "${CDBCM_FC2D_CHECKER}")
    add_test(NAME fc2d/independent_check
             COMMAND "${CDBCM_PYTHON3}" "${CDBCM_FC2D_CHECKER}" "${CDBCM_FC2D_SOLUTIONS}" ${CDBCM_FC2D_FILES})
    set_tests_properties(fc2d/independent_check PROPERTIES FIXTURES_REQUIRED fc2d_solutions LABELS fc2d)
  endif()
  # A file the reader rejects must make the program fail, with its message on stderr.
  add_test(NAME fc2d/unreadable_file_fails
           COMMAND cdbcm-fc2d "${PROJECT_SOURCE_DIR}/tests/fuzz/regressions/invalid_huge_nc.dat")
  set_tests_properties(fc2d/unreadable_file_fails PROPERTIES WILL_FAIL TRUE LABELS fc2d)
  add_test(NAME fc2d/start
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:cdbcm-fc2d>
                   -DFILE=${PROJECT_SOURCE_DIR}/tests/data/fc2d/FrictionContactProblem00071.dat
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fc2d_start -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_fc2d_start.cmake")
  set_tests_properties(fc2d/start PROPERTIES LABELS fc2d)
  # The focused passes are the program's default; the row update alone means plain sweeps, and the
  # two asked for together are refused, naming the option.
  set(CDBCM_FC2D_2020 "${PROJECT_SOURCE_DIR}/tests/data/fc2d/fc2d_granularflowonwall_02020_00213.dat")
  add_test(NAME fc2d/focused_by_default COMMAND cdbcm-fc2d "${CDBCM_FC2D_2020}")
  set_tests_properties(fc2d/focused_by_default PROPERTIES LABELS fc2d
                       PASS_REGULAR_EXPRESSION "02020_00213 +2020 +[0-9]+ .*focused passes: [1-9][0-9]* visits")
  add_test(NAME fc2d/rows_mean_plain_sweeps COMMAND cdbcm-fc2d --update rows "${CDBCM_FC2D_2020}")
  set_tests_properties(fc2d/rows_mean_plain_sweeps PROPERTIES LABELS fc2d
                       FAIL_REGULAR_EXPRESSION "focused passes" PASS_REGULAR_EXPRESSION "02020_00213 +2020 +[0-9]+ ")
  add_test(NAME fc2d/rows_with_passes_rejected COMMAND cdbcm-fc2d --update rows --focus-sweeps 5 "${CDBCM_FC2D_2020}")
  set_tests_properties(fc2d/rows_with_passes_rejected PROPERTIES LABELS fc2d
                       PASS_REGULAR_EXPRESSION "focus_sweeps.*incremental update")
  add_test(NAME fc2d/help COMMAND cdbcm-fc2d --help)
  set_tests_properties(fc2d/help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: cdbcm-fc2d" LABELS fc2d)
  # tools/compare_siconos.py (side by side with Siconos' NSGS, docs/performance.md) on a
  # 2x2-block file and a CSparse one (converted for Siconos), 1 repetition. Only where
  # /usr/bin/python3 imports siconos (Debian's python3-siconos: scripts/install-deps.sh
  # --comparisons); CI does not install it.
  execute_process(COMMAND /usr/bin/python3 -c "import siconos.numerics"
                  RESULT_VARIABLE CDBCM_SICONOS_IMPORT OUTPUT_QUIET ERROR_QUIET)
  if(CDBCM_SICONOS_IMPORT EQUAL 0 AND EXISTS "${CDBCM_FC2D_CHECKER}")
    add_test(NAME fc2d/compare_siconos
             COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/check_compare_siconos.py" $<TARGET_FILE:cdbcm-fc2d>
                     "${CMAKE_CURRENT_BINARY_DIR}/compare_siconos"
                     "${PROJECT_SOURCE_DIR}/tests/data/fc2d/FrictionContactProblem00071.dat"
                     "${PROJECT_SOURCE_DIR}/tests/data/fc2d/fc2d_granularflowonwall_00667_00000.dat")
    set_tests_properties(fc2d/compare_siconos PROPERTIES LABELS fc2d TIMEOUT 60)
  endif()
endif()

# The mill program end to end: a short run whose outputs are checked against docs/mill.md by
# tools/check_mill_run.py, the build-only report, and config errors named before any work.
if(CDBCM_BUILD_APPS)
  find_program(CDBCM_PYTHON3 NAMES python3 HINTS /usr/bin)
  set(CDBCM_MILL_RUN "${CMAKE_CURRENT_BINARY_DIR}/mill_short_run")
  add_test(NAME mill/short_run
           COMMAND cdbcm-mill --preset demo --set drum.revolutions=0.02 --set output.samples=10
                   --set output.vtk_interval=0.005 --set numerics.time_step=5e-5 --output-dir "${CDBCM_MILL_RUN}")
  set_tests_properties(mill/short_run PROPERTIES FIXTURES_SETUP mill_short_run LABELS mill)
  if(CDBCM_PYTHON3)
    add_test(NAME mill/short_run_outputs
             COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/check_mill_run.py" "${CDBCM_MILL_RUN}" 0.02 10)
    set_tests_properties(mill/short_run_outputs PROPERTIES FIXTURES_REQUIRED mill_short_run LABELS mill)
  endif()
  # Checkpoints and --resume (docs/mill.md): a run stopped, crashed or killed in each way and
  # resumed must end byte-identical to the uninterrupted run A (tools/check_resume.py).
  if(CDBCM_PYTHON3)
    set(CDBCM_RESUME_DIR "${CMAKE_CURRENT_BINARY_DIR}/mill_resume")
    add_test(NAME mill/resume_reference
             COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/check_resume.py" $<TARGET_FILE:cdbcm-mill>
                     "${CDBCM_RESUME_DIR}" reference)
    set_tests_properties(mill/resume_reference PROPERTIES FIXTURES_SETUP mill_resume_reference LABELS mill)
    foreach(scenario IN ITEMS stop sigint crash crash_in_write kill9 mismatch stop_rigid)
      add_test(NAME mill/resume_${scenario}
               COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/check_resume.py" $<TARGET_FILE:cdbcm-mill>
                       "${CDBCM_RESUME_DIR}" ${scenario})
      set_tests_properties(mill/resume_${scenario} PROPERTIES FIXTURES_REQUIRED mill_resume_reference LABELS mill)
    endforeach()
  endif()
  add_test(NAME mill/build_only_report COMMAND cdbcm-mill --preset ball_number_25 --build-only)
  set_tests_properties(mill/build_only_report PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "\"table2_U\": 3\\.[01][0-9]*,")
  # Every preset of docs/mill.md is placed and tessellated (issue #13: the dense charges used to
  # fail placement): the report must show a placement without overlap.
  foreach(preset IN ITEMS ball_size_5mm ball_size_10mm ball_size_15mm ball_size_20mm ball_size_25mm
                          ball_number_10 ball_number_20 ball_number_25 ball_number_30 ball_number_50 demo)
    add_test(NAME mill/build_only_${preset} COMMAND cdbcm-mill --preset ${preset} --build-only)
    set_tests_properties(mill/build_only_${preset} PROPERTIES LABELS mill TIMEOUT 60
                         PASS_REGULAR_EXPRESSION "\"max_overlap\": 0\.0,")
  endforeach()
  add_test(NAME mill/unknown_key_rejected COMMAND cdbcm-mill --set drum.bogus=1 --build-only)
  set_tests_properties(mill/unknown_key_rejected PROPERTIES LABELS mill PASS_REGULAR_EXPRESSION "drum\\.bogus")
  # A misspelt group lists the valid top-level keys (it said "valid keys of nosuch:" with none).
  add_test(NAME mill/unknown_group_lists_top_level_keys COMMAND cdbcm-mill --set nosuch.key=1 --build-only)
  set_tests_properties(mill/unknown_group_lists_top_level_keys PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "nosuch\\.key: .*valid top-level keys: drum, powder, material")
  add_test(NAME mill/unknown_solver_rejected COMMAND cdbcm-mill --set numerics.solver=newton --build-only)
  set_tests_properties(mill/unknown_solver_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "numerics\\.solver.*\"nlgs\", \"subspace\", \"anderson\" or \"focused\", got \"newton\"")
  add_test(NAME mill/unknown_sweep_rejected COMMAND cdbcm-mill --set numerics.sweep=random --build-only)
  set_tests_properties(mill/unknown_sweep_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "numerics\\.sweep.*\"shuffled\", \"forward\", .*got \"random\"")
  add_test(NAME mill/out_of_range_rejected COMMAND cdbcm-mill --set material.alpha=1.5 --build-only)
  set_tests_properties(mill/out_of_range_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "material\\.alpha.*1\\.5")
  add_test(NAME mill/missing_config_rejected COMMAND cdbcm-mill --config "${CMAKE_CURRENT_BINARY_DIR}/no_such_file.json")
  set_tests_properties(mill/missing_config_rejected PROPERTIES LABELS mill PASS_REGULAR_EXPRESSION "cannot open")
  add_test(NAME mill/unknown_option_rejected COMMAND cdbcm-mill --frobnicate)
  set_tests_properties(mill/unknown_option_rejected PROPERTIES LABELS mill PASS_REGULAR_EXPRESSION "--frobnicate")
endif()

# One command-line convention (apps/common/cli.hpp): every program and example answers --help
# (status 0, usage with the defaults), an unknown option and a bad value (status 2, a message
# naming the option and the value). Each entry: target | a bad value | the regex its message must
# match (@@ separates arguments).
set(cdbcm_cli_programs "")
if(CDBCM_BUILD_APPS)
  list(APPEND cdbcm_cli_programs
    "cdbcm-mill|--stop-after-steps@@zero|--stop-after-steps: .*zero"
    "cdbcm-fc2d|--relaxation=2.5@@x.dat|--relaxation: must lie in \\(0, 2\\), got 2.5")
endif()
if(CDBCM_BUILD_EXAMPLES)
  list(APPEND cdbcm_cli_programs
    "example_01_drop|--output-dir|--output-dir: 1 required DIR missing"
    "example_02_incline|--output-dir|--output-dir: 1 required DIR missing"
    "example_03_crush_one_particle|--alpha@@2|--alpha: must lie in \\[0, 1\\], got 2"
    "example_04_ball_mill|--seed=-4|--seed: must not be negative, got -4"
    "example_05_custom_law|--soft-factor@@abc|--soft-factor: expected a finite number, got 'abc'"
    "example_06_custom_restitution|--output-dir|--output-dir: 1 required DIR missing"
    "example_07_custom_sweep|--output-dir|--output-dir: 1 required DIR missing"
    "example_08_drum_flow|--time-step@@-1e-4|--time-step: must be > 0, got -1e-4")
endif()
foreach(entry IN LISTS cdbcm_cli_programs)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 target)
  list(GET fields 1 bad_value)
  list(GET fields 2 bad_value_regex)
  # The name the program calls itself: an example's target is example_<folder>, its file <folder>.
  string(REGEX REPLACE "^example_" "" shown "${target}")
  set(check -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cli.cmake")
  add_test(NAME cli/${shown}/help
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${target}> -DARGS=--help -DSTATUS=0
                   "-DREGEX=Usage: ${shown} \\[OPTIONS\\].*--output-dir|Usage: ${shown} \\[OPTIONS\\].*default: " ${check})
  add_test(NAME cli/${shown}/version
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${target}> -DARGS=--version -DSTATUS=0
                   "-DREGEX=^${shown} \\(cdbcm ${PROJECT_VERSION}\\)" ${check})
  add_test(NAME cli/${shown}/unknown_option
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${target}> -DARGS=--no-such-option -DSTATUS=2
                   "-DREGEX=^${shown}: .*--no-such-option" ${check})
  add_test(NAME cli/${shown}/bad_value
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${target}> "-DARGS=${bad_value}" -DSTATUS=2
                   "-DREGEX=^${shown}: ${bad_value_regex}" ${check})
  set_tests_properties(cli/${shown}/help cli/${shown}/version cli/${shown}/unknown_option cli/${shown}/bad_value
                       PROPERTIES LABELS cli)
endforeach()
if(CDBCM_BUILD_EXAMPLES)
  # A crushing series writes one row per seed into strengths.csv (rewritten after every seed).
  add_test(NAME examples/03_crush_one_particle/series
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:example_03_crush_one_particle>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/crush_series -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_crush_series.cmake")
  set_tests_properties(examples/03_crush_one_particle/series PROPERTIES LABELS cli)
endif()
add_test(NAME cli/headers_do_not_include_cli11
         COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/cli/no_cli11_in_headers.cmake")
set_tests_properties(cli/headers_do_not_include_cli11 PROPERTIES LABELS cli)
if(CDBCM_BUILD_APPS)
  # --opt=value and --opt value are the same; --set takes a bare word as a string (a number key
  # then says it wanted a number, naming the key and the word).
  add_test(NAME cli/cdbcm-mill/equals_form
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:cdbcm-mill>
                   "-DARGS=--preset=ball_number_25@@--set=drum.rpm=40@@--build-only" -DSTATUS=0
                   "-DREGEX=\"table2_U\": 3\\.[01]" ${check})
  add_test(NAME cli/cdbcm-mill/set_bare_word
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:cdbcm-mill>
                   "-DARGS=--set@@drum.rpm=fast@@--build-only" -DSTATUS=2
                   "-DREGEX=^cdbcm-mill: drum\\.rpm: expected a number, got a string \\(\"fast\"\\)" ${check})
  add_test(NAME cli/cdbcm-mill/negative_seed
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:cdbcm-mill> "-DARGS=--seed@@-1@@--build-only"
                   -DSTATUS=2 "-DREGEX=^cdbcm-mill: --seed: must not be negative, got -1" ${check})
  set_tests_properties(cli/cdbcm-mill/equals_form cli/cdbcm-mill/set_bare_word cli/cdbcm-mill/negative_seed
                       PROPERTIES LABELS cli)
endif()

# libFuzzer harness of the FC2D reader: built only by clang; the CTest case replays the
# regression inputs and the data files once (scripts/fuzz-fc2d.sh runs the real campaign).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_executable(cdbcm_fuzz_fc2d_reader "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fc2d_reader_fuzzer.cpp")
  target_link_libraries(cdbcm_fuzz_fc2d_reader PRIVATE cdbcm_dev)
  target_compile_options(cdbcm_fuzz_fc2d_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(cdbcm_fuzz_fc2d_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  file(GLOB CDBCM_FUZZ_INPUTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/*.dat"
       "${PROJECT_SOURCE_DIR}/tests/data/fc2d/*.dat")
  add_test(NAME fuzz/fc2d_reader_replay COMMAND cdbcm_fuzz_fc2d_reader ${CDBCM_FUZZ_INPUTS})
  set_tests_properties(fuzz/fc2d_reader_replay PROPERTIES LABELS fuzz)
endif()

# ---- compile-time guarantees of the public API (static, odr, compile_fail) ------------------
# tests/static/*.test.cpp is built by the module glob above (cdbcm_test_static); this block adds
# the checks that are not doctest binaries. Labels: static, odr, compile_fail.
set(cdbcm_ct_include_dir "${PROJECT_SOURCE_DIR}/include")

# The umbrella header includes every public header (kept by hand, checked here).
add_test(NAME static/umbrella_includes_every_public_header
         COMMAND ${CMAKE_COMMAND} -DCDBCM_INCLUDE_DIR=${cdbcm_ct_include_dir}
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/static/umbrella_check.cmake")
set_tests_properties(static/umbrella_includes_every_public_header PROPERTIES LABELS static)

# Self-contained headers: one translation unit per public header, including only that header
# (twice, so that a missing include guard fails too). Part of the default build, so a header
# that needs an include it does not have breaks `cmake --build`. A compile-only check: the
# sanitizer build, which runs code, leaves it out (the headers' includes resolve against the same
# libstdc++ under GCC and Clang, so it would only repeat it, slowly).
if(CDBCM_BUILD_API_CHECKS AND NOT CDBCM_SANITIZE)
file(GLOB_RECURSE cdbcm_ct_public_headers CONFIGURE_DEPENDS RELATIVE "${cdbcm_ct_include_dir}"
     "${cdbcm_ct_include_dir}/cdbcm/*.hpp")
list(FILTER cdbcm_ct_public_headers EXCLUDE REGEX "/detail/")
# Umbrella headers (cdbcm/cdbcm.hpp and the module headers cdbcm/<module>.hpp) hold nothing but
# includes of headers checked here, so they are self-contained by construction, and the ODR units
# and tests/static/concepts.test.cpp compile cdbcm/cdbcm.hpp, which includes every module header.
# Compiling each alone cost about 175 s of CPU per build (cdbcm.hpp alone about 30 s): left out.
set(cdbcm_ct_umbrellas "")
foreach(cdbcm_ct_header IN LISTS cdbcm_ct_public_headers)
  file(STRINGS "${cdbcm_ct_include_dir}/${cdbcm_ct_header}" cdbcm_ct_lines)
  set(cdbcm_ct_code "")
  foreach(cdbcm_ct_line IN LISTS cdbcm_ct_lines)
    if(NOT cdbcm_ct_line MATCHES "^[ \t]*(#include |#pragma once|//|$)")
      set(cdbcm_ct_code "${cdbcm_ct_line}")
      break()
    endif()
  endforeach()
  if(cdbcm_ct_code STREQUAL "")
    list(APPEND cdbcm_ct_umbrellas "${cdbcm_ct_header}")
  endif()
endforeach()
list(REMOVE_ITEM cdbcm_ct_public_headers ${cdbcm_ct_umbrellas})
# Headers known not to be self-contained would be listed here, each with the reason; none are.
set(cdbcm_ct_not_self_contained "")
list(REMOVE_ITEM cdbcm_ct_public_headers ${cdbcm_ct_not_self_contained})
set(cdbcm_ct_header_sources "")
foreach(cdbcm_ct_header IN LISTS cdbcm_ct_public_headers)
  string(REGEX REPLACE "[/.]" "_" cdbcm_ct_stem "${cdbcm_ct_header}")
  set(cdbcm_ct_source "${CMAKE_CURRENT_BINARY_DIR}/self_contained/${cdbcm_ct_stem}.cpp")
  # file(CONFIGURE) rewrites only on change, so reconfiguring does not rebuild every unit.
  file(CONFIGURE OUTPUT "${cdbcm_ct_source}" CONTENT "#include \"${cdbcm_ct_header}\"\n#include \"${cdbcm_ct_header}\"\n" @ONLY)
  list(APPEND cdbcm_ct_header_sources "${cdbcm_ct_source}")
endforeach()
add_library(cdbcm_self_contained_headers OBJECT ${cdbcm_ct_header_sources})
target_link_libraries(cdbcm_self_contained_headers PRIVATE cdbcm_dev)
endif()

# ODR: two translation units including the umbrella header, linked into one program. A link-time
# check of the headers, like the self-contained one: the sanitizer build leaves it out too (two
# units that instantiate the whole library, about 120 s of CPU in Release, for no new check).
if(CDBCM_BUILD_API_CHECKS AND NOT CDBCM_SANITIZE)
add_executable(cdbcm_test_odr "${CMAKE_CURRENT_SOURCE_DIR}/odr/odr_a.cpp"
               "${CMAKE_CURRENT_SOURCE_DIR}/odr/odr_b.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/odr/odr_main.cpp")
target_link_libraries(cdbcm_test_odr PRIVATE cdbcm_dev)
add_test(NAME odr/two_translation_units COMMAND cdbcm_test_odr)
set_tests_properties(odr/two_translation_units PROPERTIES LABELS odr)
endif()

# Compile-fail checks, in the builds that keep CDBCM_BUILD_API_CHECKS (the default), the sanitizer
# build included (CI compiles that one with Clang, whose diagnostics are its own): each file must
# be rejected with a diagnostic naming the unmet requirement. The command line comes from the
# targets' include directories, so a fresh machine needs nothing else; the flags go through a
# response file because they are only known at generate time.
if(CDBCM_BUILD_API_CHECKS)
set(cdbcm_ct_flags_file "${CMAKE_CURRENT_BINARY_DIR}/compile_fail/flags_$<CONFIG>.rsp")
set(cdbcm_ct_eigen_dirs "$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>")
set(cdbcm_ct_boost_dirs "$<TARGET_PROPERTY:Boost::headers,INTERFACE_INCLUDE_DIRECTORIES>")
file(GENERATE OUTPUT "${cdbcm_ct_flags_file}" CONTENT
"-std=c++20
-fsyntax-only
\"-I${cdbcm_ct_include_dir}\"
$<$<BOOL:${cdbcm_ct_eigen_dirs}>:\"-I$<JOIN:${cdbcm_ct_eigen_dirs},\"\n\"-I>\">
$<$<BOOL:${cdbcm_ct_boost_dirs}>:\"-I$<JOIN:${cdbcm_ct_boost_dirs},\"\n\"-I>\">
")
set(cdbcm_ct_driver "${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/run_compile_fail.cmake")
# name | regexes the diagnostic must match, separated by @@; the last one is GCC-specific
set(cdbcm_ct_cases
  "config_missing_sweep_order|SimulatorConfig@@typename C::sweep_order' is invalid"
  "law_missing_name|SimulatorConfig@@ContactLaw@@required expression 'L::name' is invalid"
  "law_solve_local_wrong_type|SimulatorConfig@@ContactLaw@@'law.solve_local\\(p, s\\)' does not satisfy return-type-requirement"
  "restitution_shift_wrong_argument|SimulatorConfig@@RestitutionRule@@'rule.shift\\(u_minus\\)' is invalid"
  "sweep_missing_arrange|SimulatorConfig@@SweepOrder@@'order.arrange\\(indices, sweep\\)' is invalid"
  "tessellation_missing_validate|bad_generator must model TessellationGenerator@@'gen.validate\\(\\)' is invalid"
  "bonding_law_missing_plastic_displacement|BondingLaw@@'L::plastic_displacement\\(s\\)' is invalid")
foreach(cdbcm_ct_case IN LISTS cdbcm_ct_cases)
  string(FIND "${cdbcm_ct_case}" "|" cdbcm_ct_bar)
  string(SUBSTRING "${cdbcm_ct_case}" 0 ${cdbcm_ct_bar} cdbcm_ct_name)
  math(EXPR cdbcm_ct_bar "${cdbcm_ct_bar} + 1")
  string(SUBSTRING "${cdbcm_ct_case}" ${cdbcm_ct_bar} -1 cdbcm_ct_expect)
  # The last regex quotes GCC's wording of the unmet requirement; other compilers are held to the
  # concept names (or static_assert message) only.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    string(REGEX REPLACE "@@[^@]*$" "" cdbcm_ct_expect "${cdbcm_ct_expect}")
  endif()
  add_test(NAME compile_fail/${cdbcm_ct_name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DFLAGS_FILE=${cdbcm_ct_flags_file}
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/${cdbcm_ct_name}.cpp "-DEXPECT=${cdbcm_ct_expect}"
                   -P "${cdbcm_ct_driver}")
  set_tests_properties(compile_fail/${cdbcm_ct_name} PROPERTIES LABELS compile_fail)
endforeach()
add_test(NAME compile_fail/config_ok
         COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DFLAGS_FILE=${cdbcm_ct_flags_file}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/config_ok.cpp -DSHOULD_COMPILE=ON
                 -P "${cdbcm_ct_driver}")
set_tests_properties(compile_fail/config_ok PROPERTIES LABELS compile_fail)
endif()
# ---- end of compile-time guarantees block ----------------------------------------------------

# tools/mill_sweep.py: two tiny cases run as parallel processes, and a Slurm script generated.
if(CDBCM_BUILD_APPS AND CDBCM_PYTHON3)
  add_test(NAME mill_sweep/two_cases_in_parallel
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --jobs 2 --output-root "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_runs" --set drum.revolutions=0.003
                   --set output.samples=3 --set output.vtk_interval=0
                   "${PROJECT_SOURCE_DIR}/studies/reduced/demo_ball_number_1.json"
                   "${PROJECT_SOURCE_DIR}/studies/reduced/demo_ball_number_2.json")
  set_tests_properties(mill_sweep/two_cases_in_parallel PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "done +demo_ball_number_1.*done +demo_ball_number_2|done +demo_ball_number_2.*done +demo_ball_number_1")
  add_test(NAME mill_sweep/slurm_script
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --output-root "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_slurm"
                   --slurm "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep.sbatch" ball_number)
  set_tests_properties(mill_sweep/slurm_script PROPERTIES LABELS mill PASS_REGULAR_EXPRESSION "runs 5 array tasks")
  add_test(NAME mill_sweep/unknown_case_rejected
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   ball_number_7)
  set_tests_properties(mill_sweep/unknown_case_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "unknown case.s. ball_number_7")
  # --seeds: one case over two seeds, each in its CASE_seedS folder, then the seed band drawn.
  add_test(NAME mill_sweep/one_case_two_seeds
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --jobs 2 --output-root "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_seeds" --seeds 3-4
                   --set drum.revolutions=0.003 --set output.samples=3 --set output.vtk_interval=0
                   "${PROJECT_SOURCE_DIR}/studies/reduced/demo_ball_number_1.json")
  set_tests_properties(mill_sweep/one_case_two_seeds PROPERTIES LABELS mill FIXTURES_SETUP mill_sweep_seeds
                       PASS_REGULAR_EXPRESSION "done +demo_ball_number_1_seed[34].*done +demo_ball_number_1_seed[34].*plot_run_groups: wrote .*seed_groups.png")
  # The same sweep again with --skip-completed runs nothing and still draws the figures.
  add_test(NAME mill_sweep/skip_completed
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --jobs 2 --output-root "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_seeds" --seeds 3-4 --skip-completed
                   --set drum.revolutions=0.003 --set output.samples=3 --set output.vtk_interval=0
                   "${PROJECT_SOURCE_DIR}/studies/reduced/demo_ball_number_1.json")
  set_tests_properties(mill_sweep/skip_completed PROPERTIES LABELS mill FIXTURES_REQUIRED mill_sweep_seeds
                       PASS_REGULAR_EXPRESSION "skipped +demo_ball_number_1_seed3.*skipped +demo_ball_number_1_seed4.*plot_run_groups: wrote"
                       FAIL_REGULAR_EXPRESSION "started")
  # tools/compare_runs.py on those two seeds: the events' rows (no breakage in 0.003 revolution).
  add_test(NAME compare_runs/two_seeds
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/compare_runs.py"
                   --group "a=${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_seeds/demo_ball_number_1_seed*")
  set_tests_properties(compare_runs/two_seeds PROPERTIES LABELS mill FIXTURES_REQUIRED mill_sweep_seeds
                       PASS_REGULAR_EXPRESSION "a \\(2 runs\\).*tension share +0 \\+- 0 .*particles with events +0 \\+- 0 ")
  # The events' statistics on two hand-made runs: tension shares 2/3 and 1/3 (mean 0.5, standard
  # deviation 0.2357), 2 and 3 particles with events (2.5 +- 0.707).
  add_test(NAME compare_runs/event_statistics
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/compare_runs.py"
                   --group "x=${PROJECT_SOURCE_DIR}/tests/data/compare_runs/run_*")
  set_tests_properties(compare_runs/event_statistics PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "tension share +0\\.5 \\+- 0\\.236 .*particles with events +2\\.5 \\+- 0\\.707 ")
  # tools/crush_stats.py on hand-made series (strengths 1 and 2 in one run, 4 in another): merged by
  # seed, mean 2.33, CV 0.65 (sample standard deviation 1.53), median 2, Weibull m 1.65 (the
  # least-squares slope on the three points), one seed never split; a seed found twice is refused.
  add_test(NAME crush_stats/merged_series
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/crush_stats.py" --label t
                   "${PROJECT_SOURCE_DIR}/tests/data/crush_stats/a" "${PROJECT_SOURCE_DIR}/tests/data/crush_stats/b"
                   --against "${PROJECT_SOURCE_DIR}/tests/data/crush_stats/a")
  set_tests_properties(crush_stats/merged_series PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "\\| t \\| 3 \\| 310 \\| 2\\.33 \\| 0\\.65 \\| 2\\.00 \\| 1\\.00 \\| 4\\.00 \\| 1\\.65 \\| 1 \\| 60 / 750 \\| 100-200 \\|.*2 of 2 within 1 %")
  # tools/grinding_kinetics.py on two hand-made runs: <d>/<d0> 1 -> 0.9 -> 0.6 and 1 -> 0.8 -> 0.5,
  # so the drops are 0.1 and 0.2 in revolution 1 (0.150 +- 0.071) and 0.3 in revolution 2 in both;
  # both reach 0.9 at revolution 1 and 0.7 at 1.5; drum work 4 and 6 J/m over 2 revolutions
  # (2.5 +- 0.707 per revolution), ball-ball dissipation 1 of 4 and 1 of 2 (0.375 +- 0.177), wall
  # dissipation 1.1 of 4 and 0.2 of 2 (0.188 +- 0.124), and (S/S0 - 1) per J/m 0.4/4 = 0.6/6 = 0.1.
  add_test(NAME grinding_kinetics/two_runs
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/grinding_kinetics.py"
                   --group "x=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/run_*")
  set_tests_properties(grinding_kinetics/two_runs PROPERTIES LABELS mill ENVIRONMENT PYTHONIOENCODING=utf-8
                       PASS_REGULAR_EXPRESSION "\\| x \\| 2 \\| 0\\.150 ± 0\\.071 \\| 0\\.300 ± 0\\.000 \\|.*\\| x \\| 0\\.550 ± 0\\.071 \\| - \\| 1\\.500 ± 0\\.141 \\| 1\\.00 ± 0\\.00 \\| 1\\.50 ± 0\\.00 \\| 2\\.500 ± 0\\.707 \\| 0\\.375 ± 0\\.177 \\| 0\\.188 ± 0\\.124 \\| 0\\.100 ± 0\\.000 \\|")
  # A run that has not completed (in_progress: 1.5 revolutions written, <d>/<d0> 1 -> 0.9 -> 0.7,
  # area-weighted 0.9 at the end) is refused by name without --partial; with it, the drops stop at
  # the shortest run's last whole revolution (revolution 1: 0.1), the runs column says it is
  # partial, and its end state is read as written: drum work 3 J/m over 1.5 revolutions (2.0 per
  # revolution), ball-ball dissipation 0.7 of 2.5 (0.28), wall 0.6 of 2.5 (0.24).
  add_test(NAME grinding_kinetics/incomplete_refused
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/grinding_kinetics.py"
                   --group "y=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/in_progress")
  set_tests_properties(grinding_kinetics/incomplete_refused PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "in_progress did not complete \\(--partial counts it as far as it got\\)")
  add_test(NAME grinding_kinetics/partial
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/grinding_kinetics.py" --partial
                   --group "x=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/run_*"
                   --group "y=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/in_progress")
  set_tests_properties(grinding_kinetics/partial PROPERTIES LABELS mill ENVIRONMENT PYTHONIOENCODING=utf-8
                       PASS_REGULAR_EXPRESSION "\\| case \\| runs \\| rev 1 \\|\n.*\n.*\n\\| y \\| 1 \\(1 partial, from 1\\.50 revolutions\\) \\| 0\\.100 ± 0\\.000 \\|\n.*\\| y \\| 0\\.700 ± 0\\.000 \\| 0\\.900 ± 0\\.000 \\| 1\\.300 ± 0\\.000 \\| 1\\.00 ± 0\\.00 \\| 1\\.50 ± 0\\.00 \\| 2\\.000 ± 0\\.000 \\| 0\\.280 ± 0\\.000 \\| 0\\.240 ± 0\\.000 \\| 0\\.100 ± 0\\.000 \\|")
  # tools/plot_breakage_maps.py draws groups of the same drum and refuses a run of another drum.
  add_test(NAME plot_breakage_maps/two_groups
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/plot_breakage_maps.py"
                   --group "x=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/run_*"
                   --group "y=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/run_a"
                   --output "${CMAKE_CURRENT_BINARY_DIR}/breakage_maps.png")
  set_tests_properties(plot_breakage_maps/two_groups PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "plot_breakage_maps: wrote .*breakage_maps.png")
  add_test(NAME plot_breakage_maps/other_drum_rejected
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/plot_breakage_maps.py"
                   --group "x=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/run_*"
                   --group "y=${PROJECT_SOURCE_DIR}/tests/data/grinding_kinetics/other_drum"
                   --output "${CMAKE_CURRENT_BINARY_DIR}/breakage_maps_rejected.png")
  set_tests_properties(plot_breakage_maps/other_drum_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "other_drum: drum diameter 0.15 m differs from the first run's 0.05 m")
  add_test(NAME crush_stats/duplicate_seed
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/crush_stats.py"
                   "${PROJECT_SOURCE_DIR}/tests/data/crush_stats/a" "${PROJECT_SOURCE_DIR}/tests/data/crush_stats/a")
  set_tests_properties(crush_stats/duplicate_seed PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "seed 1 appears twice")
  add_test(NAME mill_sweep/seeds_slurm_script
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --output-root "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_slurm_seeds" --seeds 1,3-4
                   --slurm "${CMAKE_CURRENT_BINARY_DIR}/mill_sweep_seeds.sbatch" ball_number_10 ball_number_20)
  set_tests_properties(mill_sweep/seeds_slurm_script PROPERTIES LABELS mill PASS_REGULAR_EXPRESSION "runs 6 array tasks")
  add_test(NAME mill_sweep/bad_seeds_rejected
           COMMAND "${CDBCM_PYTHON3}" "${PROJECT_SOURCE_DIR}/tools/mill_sweep.py" --program $<TARGET_FILE:cdbcm-mill>
                   --seeds 4-2 ball_number_10)
  set_tests_properties(mill_sweep/bad_seeds_rejected PROPERTIES LABELS mill
                       PASS_REGULAR_EXPRESSION "--seeds: expected seeds like 1-4 or 1,3,5, got '4-2'")
endif()
