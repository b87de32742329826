// Stage 6, continued — the roughness threshold ϖ.
//
// The paper picks ϖ by hand from training fragments (§4). sherd picks it
// from the distribution of e_{k,r} on the mesh itself: Otsu's threshold on
// log10 e_{k,r} (roughness spans decades, and its two populations are
// separated on a log scale), with e floored at `log_floor` because exactly
// flat regions give e ≈ 0. The result is clamped to [minimum, maximum]: a
// mesh without any fracture must not be split in two by force (its Otsu
// threshold lands inside the smooth population, below `minimum`), and an
// all-rough mesh must not have half its points called smooth.
#pragma once

#include <optional>
#include <span>
#include <string>

namespace sherd {

struct RoughThresholdParams {
  /// ϖ given by the user (dimensionless, like e_{k,r}); empty = automatic.
  std::optional<double> fixed;
  /// Floor under e before taking the log.
  double log_floor = 1e-4;
  /// Smallest automatic ϖ. Default chosen by the quality sweep (bench/README.md).
  double minimum = 0.005;
  /// Largest automatic ϖ. Default chosen by the quality sweep (bench/README.md).
  double maximum = 0.2;
};

struct RoughThreshold {
  double value = 0;        ///< ϖ used
  bool automatic = false;  ///< chosen by Otsu, not given
  double otsu = 0;         ///< Otsu's threshold before clamping (automatic only)
  double separability = 0; ///< between-class / total variance of log e, 0..1
  /// Automatic, inside the clamp, and separability under weak_separability:
  /// the sample has no clear two populations, so the split, and the face
  /// types that follow from it, are uncertain.
  bool weak = false;
};

/// Separability below which an automatic split inside the clamp is weak.
/// Every synthetic fragment of the benchmark sits at 0.79 or above; real
/// carved scans (venus, head, cake of bench/README.md) at 0.62–0.72.
inline constexpr double weak_separability = 0.75;

/// ϖ for this mesh from a sample of roughness values, each counted with its
/// weight (empty: weight 1). The pipeline passes one value per face — its
/// interior median — weighted by the face's vertex count (see
/// face_types.h), which keeps the seam tails of creases out of the split.
[[nodiscard]] RoughThreshold choose_rough_threshold(std::span<const float> roughness,
                                                    const RoughThresholdParams& params = {},
                                                    std::span<const float> weights = {});

}  // namespace sherd
