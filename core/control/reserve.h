#pragma once
// Reserve per frequency-control product, in MW: the P+ / P− vectors of the paper's eqs. (1)–(6).
// One type serves the HPP request, the per-plant and the per-asset split and the asset FC
// settings; equality is member-wise (defaulted), so a comparison never forgets a product.

#include <cstddef>
#include <stdexcept>

namespace hpp {

enum class Product : std::size_t { kFfr = 0, kFcr = 1, kFrr = 2 };
inline constexpr std::size_t kProductCount = 3;

// All ≥ 0 where a block validates them. FRR is carried to the assets for completeness; only the
// HPPC acts on it.
struct Reserve {
  double ffr_mw = 0.0;
  double fcr_mw = 0.0;
  double frr_mw = 0.0;

  double& operator[](Product p) {
    switch (p) {
      case Product::kFfr: return ffr_mw;
      case Product::kFcr: return fcr_mw;
      case Product::kFrr: return frr_mw;
    }
    throw std::out_of_range("Reserve: bad product");
  }
  double operator[](Product p) const { return const_cast<Reserve&>(*this)[p]; }
  double total_mw() const { return ffr_mw + fcr_mw + frr_mw; }
  friend bool operator==(const Reserve&, const Reserve&) = default;
};

}  // namespace hpp
