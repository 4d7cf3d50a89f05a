#include "search/synthetic_pdfs.h"

#include <cmath>

#include "core/error.h"
#include "core/util/random.h"

namespace choreo::search {
namespace {

// Marsaglia and Tsang; shape < 1 by the boost u^(1/shape).
double Gamma(double shape, util::Random& random) {
  if (shape < 1.0)
    return Gamma(shape + 1.0, random) * std::pow(1.0 - random.Uniform(), 1.0 / shape);
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x, v;
    do {
      x = random.Normal();
      v = 1.0 + c * x;
    } while (v <= 0.0);
    v = v * v * v;
    const double u = 1.0 - random.Uniform();  // (0, 1]: log is finite
    if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v;
  }
}

std::vector<double> Dirichlet(const std::vector<double>& alpha, util::Random& random) {
  std::vector<double> x(alpha.size());
  double sum = 0.0;
  for (std::size_t b = 0; b < alpha.size(); ++b) sum += x[b] = Gamma(alpha[b], random);
  for (double& v : x) v /= sum;
  return x;
}

}  // namespace

SyntheticPdfs MakeSyntheticPdfs(std::size_t count, const SyntheticPdfSettings& settings,
                                std::uint64_t draw) {
  Require(settings.bins >= 2 && settings.styles >= 1 && settings.style_alpha > 0 &&
              settings.concentration > 0 && settings.epsilon >= 0,
          ErrorKind::kUsage, "synthetic PDFs: bad settings");
  const int bins = settings.bins;
  util::Random style_random(settings.seed);
  std::vector<std::vector<double>> centres;
  for (int s = 0; s < settings.styles; ++s) {
    centres.push_back(Dirichlet(std::vector<double>(bins, settings.style_alpha), style_random));
  }
  SyntheticPdfs out;
  out.bins = bins;
  out.pdfs.resize(count * bins);
  out.styles.resize(count);
  util::Random random(settings.seed * 0x9e3779b97f4a7c15ull + draw + 1);
  std::vector<double> alpha(bins);
  for (std::size_t i = 0; i < count; ++i) {
    const int style = static_cast<int>(i % settings.styles);
    // A floor on alpha keeps Gamma draws away from denormals.
    for (int b = 0; b < bins; ++b) {
      alpha[b] = std::max(settings.concentration * centres[style][b], 1e-3);
    }
    const std::vector<double> p = Dirichlet(alpha, random);
    const double norm = 1.0 + bins * settings.epsilon;
    for (int b = 0; b < bins; ++b) {
      out.pdfs[i * bins + b] = static_cast<float>((p[b] + settings.epsilon) / norm);
    }
    out.styles[i] = style;
  }
  return out;
}

}  // namespace choreo::search
