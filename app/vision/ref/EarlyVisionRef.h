// CPU reference of the early-vision stages (EarlyVision.h) with OpenCV: the oracle the GPU kernels
// are tested against, and the first part of the cpu backend. Images are cv::Mat, CV_32FC4 RGBA in
// [0,1] for colour and CV_32FC1 for gray, in working-image pixels.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "core/Frame.h"
#include "vision/VisionParams.h"

namespace saccade::vision::ref {

// The frame resized to width x height: cv::resize INTER_LINEAR's weights on the frame's floats
// (tests/vision/EarlyVisionCpuTest.cpp checks it, the gray, the pyramid and Sobel against OpenCV).
cv::Mat resizeFrame(const core::Frame& frame, int width, int height);
// Same into `out` (reused when it has the size), and the gray of the result into `gray` if given.
void resizeFrameInto(const core::Frame& frame, int width, int height, cv::Mat& out, cv::Mat* gray);
// Levels 0..levels-1; level l+1 is level l resized to max(1, W>>(l+1)) x max(1, H>>(l+1)).
void buildPyramidInto(const cv::Mat& level0, int levels, std::vector<cv::Mat>& pyramid);
// Foveated image: per pixel, lod = clamp(log2(dist/r), 0, levels-1) blends the two nearest levels,
// each sampled bilinearly at the pixel (cv::resize INTER_LINEAR's mapping, clamp-to-edge); rows
// split over cv::parallel_for_, log2 by a polynomial (~1 ulp).
// Into `out`, and its gray (cv::COLOR_RGBA2GRAY's weights) into `gray` if given, in the same pass.
void foveateInto(const std::vector<cv::Mat>& pyramid, core::Point2f gaze, float radiusPx, cv::Mat& out, cv::Mat* gray);

struct EdgesRef {
  cv::Mat magnitude;            // CV_32FC1
  cv::Mat mask;                 // CV_8UC1, 0 or 1
  std::vector<uint32_t> words;  // the mask as W*H words, 0 or 1: what the Hough code reads
  uint32_t count = 0;
};
// 3x3 Sobel (BORDER_REFLECT_101), magnitude, mask (bytes and words) = magnitude > threshold,
// count; one pass.
void sobelEdgesInto(const cv::Mat& gray, float threshold, EdgesRef& edges);

struct EarlyVisionRef {
  cv::Mat working;
  std::vector<cv::Mat> pyramid;
  cv::Mat fovea, gray;
  cv::Mat sharpGray;  // gray of `working` (unfoveated): the CNN's input when cnn.input = sharp
  EdgesRef edges;
};
EarlyVisionRef runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& settings);
// Same into `out`, whose images are reused from frame to frame (the cpu backend keeps one).
void runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& settings, EarlyVisionRef& out);

}  // namespace saccade::vision::ref
