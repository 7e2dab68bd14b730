#include <cranio/compare.h>

namespace cranio {

Similarity lps_to_head(const Eigen::Vector3d& origin_lps) {
  // head x = left = LPS x; head y = superior = LPS z; head z = anterior = -LPS y.
  Similarity T;
  T.R << 1, 0, 0,  //
      0, 0, 1,     //
      0, -1, 0;
  T.t = -(T.R * origin_lps);
  return T;
}

}  // namespace cranio
