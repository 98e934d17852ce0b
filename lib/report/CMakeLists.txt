# Aggregation, tables, plots (gnuplot child process), episode maps (OpenCV), thresholds.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
beyond_module(report DEPS beyond::eval ${OpenCV_LIBS})
