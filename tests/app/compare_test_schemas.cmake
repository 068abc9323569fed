# ctest test_schemas_up_to_date: configs/schema/tests/ must hold exactly what
#   interlock describe --write-schemas DIR
# writes (one TEST.schema.json per test with an option declaration, each equal to
# `interlock describe TEST --format json`), so that a shipped schema cannot go stale.
# Regenerate: interlock describe --write-schemas configs/schema/tests
# Arguments: -DINTERLOCK=<binary> -DSHIPPED=<configs/schema/tests> -DWORK=<scratch dir>
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${INTERLOCK} describe --write-schemas ${WORK}
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "interlock describe --write-schemas failed (${status})")
endif()
file(GLOB written RELATIVE ${WORK} ${WORK}/*.schema.json)
file(GLOB shipped RELATIVE ${SHIPPED} ${SHIPPED}/*.schema.json)
list(SORT written)
list(SORT shipped)
set(fix "regenerate with: interlock describe --write-schemas configs/schema/tests")
if(NOT written STREQUAL shipped)
  message(FATAL_ERROR "configs/schema/tests holds [${shipped}], the tests declare [${written}]; ${fix}")
endif()
foreach(name IN LISTS written)
  file(READ ${WORK}/${name} fresh)
  file(READ ${SHIPPED}/${name} old)
  if(NOT fresh STREQUAL old)
    message(FATAL_ERROR "configs/schema/tests/${name} differs from `interlock describe` (stale); ${fix}")
  endif()
endforeach()
