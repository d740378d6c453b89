# System tests of `levyswarm experiment` and `levyswarm report` (tests/system/experiment_tests.py).
foreach(t resume_after_kill censored_reported interrupt_keeps_finished bad_file_is_one_line
          distributed_equals_embedded stale_trials_refused fig8_matches_docs
          strategy_settings_reach_the_trial underwater_survey_targets_detectable)
  add_test(NAME system.experiment.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiment_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin)
  set_tests_properties(system.experiment.${t} PROPERTIES LABELS system TIMEOUT 600)
endforeach()
# The distributed test starts DDS processes: it holds the lock the other DDS tests hold.
set_tests_properties(system.experiment.distributed_equals_embedded PROPERTIES RESOURCE_LOCK dds)
