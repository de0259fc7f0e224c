// Implementation of the early-vision CPU reference (EarlyVisionRef.h).
#include "vision/ref/EarlyVisionRef.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace saccade::vision::ref {

cv::Mat resizeFrame(const core::Frame& frame, int width, int height) {
  cv::Mat rgba8(frame.height, frame.width, CV_8UC4, const_cast<uint8_t*>(frame.rgba.data()));
  cv::Mat f;
  rgba8.convertTo(f, CV_32FC4, 1.0 / 255.0);
  cv::Mat out;
  cv::resize(f, out, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
  return out;
}

std::vector<cv::Mat> buildPyramid(const cv::Mat& level0, int levels) {
  std::vector<cv::Mat> pyr{level0};
  for (int l = 1; l < levels; ++l) {
    cv::Mat next;
    cv::resize(pyr.back(), next, cv::Size(std::max(1, level0.cols >> l), std::max(1, level0.rows >> l)), 0, 0,
               cv::INTER_LINEAR);
    pyr.push_back(next);
  }
  return pyr;
}

cv::Mat foveate(const std::vector<cv::Mat>& pyramid, core::Point2f gaze, float radiusPx) {
  const int W = pyramid[0].cols, H = pyramid[0].rows;
  std::vector<cv::Mat> up{pyramid[0]};
  for (size_t l = 1; l < pyramid.size(); ++l) {
    cv::Mat u;
    cv::resize(pyramid[l], u, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
    up.push_back(u);
  }
  const float maxLod = static_cast<float>(pyramid.size() - 1);
  cv::Mat out(H, W, CV_32FC4);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const float dist = std::hypot(static_cast<float>(x) - gaze.x, static_cast<float>(y) - gaze.y);
      const float lod = dist > 0.0f ? std::clamp(std::log2(dist / radiusPx), 0.0f, maxLod) : 0.0f;
      const int l1 = static_cast<int>(std::floor(lod));
      const int l2 = std::min(l1 + 1, static_cast<int>(maxLod));
      const float m = lod - static_cast<float>(l1);
      const cv::Vec4f a = up[static_cast<size_t>(l1)].at<cv::Vec4f>(y, x);
      const cv::Vec4f b = up[static_cast<size_t>(l2)].at<cv::Vec4f>(y, x);
      out.at<cv::Vec4f>(y, x) = a * (1.0f - m) + b * m;
    }
  }
  return out;
}

cv::Mat toGray(const cv::Mat& rgba) {
  cv::Mat g;
  cv::cvtColor(rgba, g, cv::COLOR_RGBA2GRAY);
  return g;
}

EdgesRef sobelEdges(const cv::Mat& gray, float threshold) {
  cv::Mat gx, gy;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
  EdgesRef e;
  cv::magnitude(gx, gy, e.magnitude);
  e.mask = e.magnitude > threshold;  // 255 where true
  e.mask /= 255;
  e.count = static_cast<uint32_t>(cv::countNonZero(e.mask));
  return e;
}

EarlyVisionRef runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& s) {
  EarlyVisionRef r;
  r.working = resizeFrame(frame, s.width, s.height);
  r.pyramid = buildPyramid(r.working, s.levels);
  r.fovea = foveate(r.pyramid, gaze, s.radiusPx);
  r.gray = toGray(r.fovea);
  r.sharpGray = toGray(r.working);
  r.edges = sobelEdges(r.gray, s.sobelThreshold);
  return r;
}

}  // namespace saccade::vision::ref
