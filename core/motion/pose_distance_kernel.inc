// The body of one pose-distance kernel variant: the including file defines CHOREO_KERNEL_ROWS (the
// function's name) and renames Eigen's namespace, so that Eigen's templates, compiled here with
// other instructions and settings, cannot be merged with the rest of the program's. Include
// nothing that includes Eigen before this file.
//
// EIGEN_FAST_MATH 0: Eigen's fast vector sqrt is an approximation (rsqrt + Newton step) while its
// scalar sqrt is exact, so an element's value would depend on whether alignment peeling computed
// it in a scalar or a vector lane, i.e. on the address of the caller's buffer.
#define EIGEN_FAST_MATH 0
#include <Eigen/Core>
#include <algorithm>

namespace choreo::motion::kernel {

void CHOREO_KERNEL_ROWS(const Sides& s, std::ptrdiff_t row0, std::ptrdiff_t rows, float* scratch,
                        float* out) {
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Map = Eigen::Map<const Matrix>;
  using Row = Eigen::Array<float, 1, Eigen::Dynamic>;
  constexpr int kXz = 48, kY = 24;
  const Map a_xz(s.a_xz + row0 * kXz, rows, kXz);
  const Map a_y(s.a_y + row0 * kY, rows, kY);
  const std::size_t block = std::size_t(kRowBlock) * kColumnBlock;
  for (std::ptrdiff_t c0 = 0; c0 < s.b_count; c0 += kColumnBlock) {
    const std::ptrdiff_t cols = std::min<std::ptrdiff_t>(kColumnBlock, s.b_count - c0);
    Eigen::Map<Matrix> s1(scratch, rows, cols), s2(scratch + block, rows, cols),
        s3(scratch + 2 * block, rows, cols);
    s1.noalias() = a_xz * Map(s.b_xz + c0 * kXz, cols, kXz).transpose();
    s2.noalias() = a_xz * Map(s.b_zx + c0 * kXz, cols, kXz).transpose();
    s3.noalias() = a_y * Map(s.b_y + c0 * kY, cols, kY).transpose();
    const Eigen::Map<const Row> norm_b(s.b_norm + c0, cols);
    for (std::ptrdiff_t i = 0; i < rows; ++i) {
      const float norm_a = s.a_norm[row0 + i];
      Eigen::Map<Row> d(out + i * s.b_count + c0, cols);
      const auto p1 = s1.row(i).array(), p2 = s2.row(i).array(), p3 = s3.row(i).array();
      d = ((norm_b + norm_a) - 2.0f * ((p1.square() + p2.square()).sqrt() + p3)).max(0.0f).sqrt();
    }
  }
}

}  // namespace choreo::motion::kernel
