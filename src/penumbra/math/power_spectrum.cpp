#include "penumbra/math/power_spectrum.h"

#include <cmath>
#include <complex>
#include <stdexcept>

namespace penumbra {

namespace {

// One DFT of n values spaced 'stride' apart, in place (twiddles[k] = exp(-2 pi i k / n)):
// radix-2 Cooley-Tukey (iterative, bit-reversed input order) when n is a power of two,
// the direct sum otherwise.
void Dft(std::complex<double>* v, int n, int stride, const std::vector<std::complex<double>>& twiddles,
         std::vector<std::complex<double>>& scratch) {
  if (n & (n - 1)) {
    for (int f = 0; f < n; ++f) {
      std::complex<double> sum = 0;
      for (int t = 0, k = 0; t < n; ++t, k = (k + f) % n) sum += v[size_t(t) * stride] * twiddles[k];
      scratch[f] = sum;
    }
  } else {
    for (int i = 0, j = 0; i < n; ++i) {
      scratch[j] = v[size_t(i) * stride];
      // j = i + 1 with its bits reversed: add 1 from the top.
      int bit = n >> 1;
      for (; j & bit; bit >>= 1) j ^= bit;
      j |= bit;
    }
    for (int half = 1; half < n; half *= 2)
      for (int start = 0; start < n; start += 2 * half)
        for (int k = 0; k < half; ++k) {
          const std::complex<double> a = scratch[start + k],
                                     b = scratch[start + k + half] * twiddles[k * (n / (2 * half))];
          scratch[start + k] = a + b;
          scratch[start + k + half] = a - b;
        }
  }
  for (int f = 0; f < n; ++f) v[size_t(f) * stride] = scratch[f];
}

std::vector<std::complex<double>> Twiddles(int n) {
  std::vector<std::complex<double>> t(n);
  for (int k = 0; k < n; ++k) t[k] = std::polar(1.0, -2 * 3.14159265358979323846 * k / n);
  return t;
}

// Radius in cycles per image of the frequency at spectrum index (fx, fy).
double Radius(int fx, int fy, int size) {
  const int wx = fx < size / 2 ? fx : fx - size, wy = fy < size / 2 ? fy : fy - size;
  return std::sqrt(double(wx * wx + wy * wy));
}

}  // namespace

std::vector<double> PowerSpectrum(const std::vector<double>& image, int width, int height) {
  if (width < 1 || height < 1 || image.size() != size_t(width) * height)
    throw std::invalid_argument("PowerSpectrum: image size does not match");
  double mean = 0;
  for (double v : image) mean += v;
  mean /= double(image.size());
  std::vector<std::complex<double>> c(image.size());
  for (size_t i = 0; i < image.size(); ++i) c[i] = image[i] - mean;
  // Separable: the rows, then the columns.
  std::vector<std::complex<double>> scratch(std::max(width, height));
  const auto rowTwiddles = Twiddles(width), columnTwiddles = Twiddles(height);
  for (int y = 0; y < height; ++y) Dft(&c[size_t(y) * width], width, 1, rowTwiddles, scratch);
  for (int x = 0; x < width; ++x) Dft(&c[x], height, width, columnTwiddles, scratch);
  std::vector<double> power(image.size());
  for (size_t i = 0; i < image.size(); ++i) power[i] = std::norm(c[i]) / double(image.size());
  return power;
}

std::vector<double> RadialAverage(const std::vector<double>& power, int size) {
  if (power.size() != size_t(size) * size) throw std::invalid_argument("RadialAverage: spectrum is not square");
  std::vector<double> sum(size / 2 + 1, 0.0), count(size / 2 + 1, 0.0);
  for (int fy = 0; fy < size; ++fy)
    for (int fx = 0; fx < size; ++fx) {
      const int bin = int(std::lround(Radius(fx, fy, size)));
      if (bin >= int(sum.size())) continue;
      sum[bin] += power[size_t(fy) * size + fx];
      count[bin] += 1;
    }
  for (size_t k = 0; k < sum.size(); ++k) sum[k] /= count[k];
  return sum;
}

double LowFrequencyPower(const std::vector<double>& power, int size, double maxRadius) {
  double sum = 0, count = 0;
  for (int fy = 0; fy < size; ++fy)
    for (int fx = 0; fx < size; ++fx) {
      const double r = Radius(fx, fy, size);
      if (r > 0 && r < maxRadius) {
        sum += power[size_t(fy) * size + fx];
        count += 1;
      }
    }
  return count > 0 ? sum / count : 0;
}

double RelativeLowFrequencyPower(const std::vector<double>& power, int size, double maxRadius) {
  double total = 0;
  for (size_t i = 1; i < power.size(); ++i) total += power[i];
  const double whiteLevel = total / double(power.size() - 1);
  return whiteLevel > 0 ? LowFrequencyPower(power, size, maxRadius) / whiteLevel : 0;
}

}  // namespace penumbra
