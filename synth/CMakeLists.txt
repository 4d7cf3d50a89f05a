# The synthetic corpus (`choreo synth`, docs/synth.md): music and dances made from a seed, written in
# the AIST++ layout, and the realism report that measures them against real motion capture.
choreo_library(choreo_synth)
target_link_libraries(choreo_synth ${CHOREO_LIBRARY_SCOPE} choreo_core choreo_storage)
