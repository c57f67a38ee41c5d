#include "base/image.h"

#include <algorithm>
#include <cmath>

namespace impasto {

namespace {
int wrap_index(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}
}  // namespace

float sample_bilinear(const ImageFloat& image, float x, float y, bool wrap) {
  const int w = image.width(), h = image.height();
  if (w == 0 || h == 0) return 0.0f;
  const float fx = x - 0.5f, fy = y - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  int x0 = int(x0f), y0 = int(y0f), x1 = x0 + 1, y1 = y0 + 1;
  if (wrap) {
    x0 = wrap_index(x0, w), x1 = wrap_index(x1, w), y0 = wrap_index(y0, h), y1 = wrap_index(y1, h);
  } else {
    x0 = std::clamp(x0, 0, w - 1), x1 = std::clamp(x1, 0, w - 1);
    y0 = std::clamp(y0, 0, h - 1), y1 = std::clamp(y1, 0, h - 1);
  }
  const float a = image.at(x0, y0) + tx * (image.at(x1, y0) - image.at(x0, y0));
  const float b = image.at(x0, y1) + tx * (image.at(x1, y1) - image.at(x0, y1));
  return a + ty * (b - a);
}

}  // namespace impasto
