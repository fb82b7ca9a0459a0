#include "peral/sim/material.hpp"

#include <array>

namespace peral::sim {
namespace {

constexpr std::array<std::string_view, kCategoryCount> kCategories{
    "floor", "wall", "ceiling", "furniture", "low_object", "target"};
constexpr std::array<std::string_view, kMaterialCount> kMaterials{
    "floor", "concrete", "wall", "wood", "fabric", "skin_clothing", "metal", "plastic", "rubber"};

// Diffuse reflectivity at ~900 nm. [T] = the table "typical reflectivity of natural and man-made
// targets at 900 nm" that laser-rangefinder makers print in their manuals (RIEGL, Jenoptik); values
// quoted from it are marked. The others are stated assumptions within the ranges given.
constexpr std::array<float, kMaterialCount> kReflectivity{
    0.24f,  // floor: smooth concrete 24 % [T]; sealed/vinyl lab floors of mid-grey tone are similar
    0.24f,  // concrete: smooth concrete 24 % [T]
    0.85f,  // wall: white masonry 85 % [T]; painted interior walls are white or off-white
    0.25f,  // wood: rough clean wood pallet 25 % [T]; desks, doors, crates, plywood ramps
    0.50f,  // fabric: assumption; textiles at 905 nm lie at 0.3-0.7 (most dyes are NIR-transparent,
            // so dark cloth is brighter than it looks)
    0.40f,  // skin_clothing: human skin ~0.5 (light) to ~0.35 (dark) near 900 nm (Anderson &
            // Parrish, "The optics of human skin", J. Invest. Dermatol. 77:13, 1981); clothing
            // 0.3-0.7: 0.4
    0.35f,  // metal: assumption; bare/brushed steel and aluminium reflect mostly specularly, the
            // diffuse part a LiDAR sees is ~0.2-0.5 depending on finish; painted metal: use paint
    0.50f,  // plastic: assumption; light grey/beige housings (monitors, bins)
    0.05f,  // rubber: black neoprene 5 % [T] (black rubber tyre wall 2 % [T])
};

template <std::size_t N>
std::string join(const std::array<std::string_view, N>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

template <typename E, std::size_t N>
std::optional<E> parse(const std::array<std::string_view, N>& names, std::string_view s) {
  for (std::size_t i = 0; i < N; ++i)
    if (names[i] == s) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace

std::string_view to_string(Category c) {
  return kCategories.at(static_cast<std::size_t>(c));
}
std::string_view to_string(Material m) {
  return kMaterials.at(static_cast<std::size_t>(m));
}
std::optional<Category> parse_category(std::string_view s) {
  return parse<Category>(kCategories, s);
}
std::optional<Material> parse_material(std::string_view s) {
  return parse<Material>(kMaterials, s);
}
std::string category_names() {
  return join(kCategories);
}
std::string material_names() {
  return join(kMaterials);
}
float default_reflectivity(Material m) {
  return kReflectivity.at(static_cast<std::size_t>(m));
}

}  // namespace peral::sim
