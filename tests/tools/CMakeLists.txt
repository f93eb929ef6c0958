# tools/plot.py against tiny synthetic output folders; needs Debian's python3-matplotlib.
add_test(NAME plot.figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot.py)
