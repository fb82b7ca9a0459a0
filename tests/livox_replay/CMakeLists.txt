peral_test(livox_replay_core_test SOURCES test_packetizer.cpp LIBS peral::livox_replay_core)
if(TARGET peral_component_sim)
  peral_test(livox_replay_e2e_test SOURCES test_replay_e2e.cpp LIBS peral::test_support)
  # The sim plugin pulls in TBB (via Embree): load it with the executable (see tests/controller).
  if(TARGET TBB::tbb)
    target_link_libraries(livox_replay_e2e_test PRIVATE TBB::tbb)
    target_link_options(livox_replay_e2e_test PRIVATE -Wl,--no-as-needed)
  endif()
endif()
