#pragma once
// Pinhole camera. Rays are generated in world space; direction is unit length, so a hit's
// ray parameter t is the camera distance.
#include <Imath/ImathVec.h>

#include <cmath>

namespace mien::render {

struct Ray {
  Imath::V3f origin;
  Imath::V3f direction;  // unit length
};

class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(const Imath::V3f& position, const Imath::V3f& look_at, const Imath::V3f& up,
                float fov_y_degrees)
      : position_(position), look_at_(look_at), up_(up), fov_y_degrees_(fov_y_degrees) {
    forward_ = (look_at - position).normalized();
    right_ = forward_.cross(up).normalized();
    true_up_ = right_.cross(forward_);
    tan_half_ = std::tan(fov_y_degrees * 3.14159265358979f / 360.0f);
  }
  // (sx, sy) in pixels from the top-left corner of a width x height image.
  Ray generate(float sx, float sy, int width, int height) const {
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const float ndc_x = (2.0f * sx / static_cast<float>(width) - 1.0f) * tan_half_ * aspect;
    const float ndc_y = (1.0f - 2.0f * sy / static_cast<float>(height)) * tan_half_;
    return {position_, (forward_ + right_ * ndc_x + true_up_ * ndc_y).normalized()};
  }
  const Imath::V3f& position() const { return position_; }
  const Imath::V3f& look_at() const { return look_at_; }
  const Imath::V3f& up() const { return up_; }
  float fov_y_degrees() const { return fov_y_degrees_; }

 private:
  Imath::V3f position_{0.0f, 0.0f, 3.0f}, look_at_{0.0f}, up_{0.0f, 1.0f, 0.0f};
  float fov_y_degrees_ = 35.0f;
  Imath::V3f forward_{0, 0, -1}, right_{1, 0, 0}, true_up_{0, 1, 0};
  float tan_half_ = 0.315f;
};

}  // namespace mien::render
