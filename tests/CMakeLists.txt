include(GoogleTest)
# One executable per test folder; tests/ mirrors src/. tests/data/ holds good and
# malformed inputs. A folder with no .cpp yet is skipped.
auvplan_test(test_model DIRS model planners LINKS auvplan_core)
auvplan_test(test_eval DIRS eval LINKS auvplan_core auvplan_io)
auvplan_test(test_io DIRS io LINKS auvplan_io)
auvplan_test(test_paper DIRS planners/paper LINKS auvplan_all)
auvplan_test(test_search DIRS planners/search LINKS auvplan_all)
auvplan_test(test_exact DIRS planners/exact LINKS auvplan_all)
auvplan_test(test_merge DIRS planners/merge LINKS auvplan_all)
auvplan_test(test_scenario DIRS scenario LINKS auvplan_all)
auvplan_test(test_env DIRS env LINKS auvplan_all)
auvplan_test(test_export DIRS export plot LINKS auvplan_all)
auvplan_test(test_replan DIRS replan LINKS auvplan_all)
auvplan_test(test_sim DIRS sim LINKS auvplan_all)
auvplan_test(test_service DIRS service LINKS auvplan_all)
auvplan_test(test_analysis DIRS analysis LINKS auvplan_all)
auvplan_test(test_cli DIRS cli LINKS auvplan_all)
auvplan_test(test_property DIRS property LINKS auvplan_all)

# The service's soak and abuse test, small (bench/load_test.py --quick: mixed clients with
# reads, events and plans, memory under --memory-budget, kill -9 under load; < 40 s). Not
# under the sanitizers (label slow), whose shadow memory the memory check would count.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME service_soak_quick
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/bench/load_test.py --quick
                   --cli $<TARGET_FILE:auvplan_cli>)
  set_tests_properties(service_soak_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS "slow;soak")
endif()
