# app/vision: the pipeline stages (GPU) and ref/, their CPU references with OpenCV (cpu backend).
add_library(saccade_vision STATIC VisionParams.cpp EarlyVision.cpp ImageFile.cpp HoughLines.cpp Hough.cpp
  SalientPoints.cpp MeanShift.cpp RunnerTrack.cpp HudReader.cpp CnnWeights.cpp CnnParams.cpp CnnStage.cpp CnnTrainer.cpp
  AimParams.cpp AimBasis.cpp AimLearn.cpp Aim.cpp VisionPipeline.cpp
  ref/EarlyVisionRef.cpp ref/HoughRef.cpp ref/CnnRef.cpp ref/AimRef.cpp ref/AimCorrelate.cpp)
target_link_libraries(saccade_vision PUBLIC saccade_core saccade_gpu ${OpenCV_LIBS} Eigen3::Eigen PRIVATE saccade_warnings)
target_include_directories(saccade_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
