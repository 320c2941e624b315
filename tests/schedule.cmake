# Read by CTest after the discovered tests: each line of schedule.tsv, "seconds<TAB>name", becomes that test's
# COST. Names that no longer exist are ignored. SHAKER_TEST_ORDER=declared keeps CTest's declared order
# instead (the in-process cases first), which finds a failure sooner: scripts/mutation-test sets it.
if("$ENV{SHAKER_TEST_ORDER}" STREQUAL "declared")
  return()
endif()
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/schedule.tsv shaker_schedule)
foreach(line IN LISTS shaker_schedule)
  if(line MATCHES "^([0-9.]+)\t(.+)$")
    set_tests_properties("${CMAKE_MATCH_2}" PROPERTIES COST ${CMAKE_MATCH_1})
  endif()
endforeach()
