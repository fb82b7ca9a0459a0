#pragma once
// Surface materials (diffuse reflectivity at the MID360's 905 nm) and semantic categories of
// world primitives. Every ray hit carries both, so the LiDAR model reads the reflectivity and
// the metrics (per-category recall) read the label. Sources of the reflectivities: see
// material.cpp and config/worlds/README.md.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace peral::sim {

/// What a primitive is, for scoring (per-category recall) and look-alike tests.
enum class Category : std::uint8_t { Floor, Wall, Ceiling, Furniture, LowObject, Target };
constexpr int kCategoryCount = 6;

/// Material of a primitive: sets its default reflectivity (a primitive may override the number).
enum class Material : std::uint8_t {
  Floor,
  Concrete,
  Wall,
  Wood,
  Fabric,
  SkinClothing,
  Metal,
  Plastic,
  Rubber
};
constexpr int kMaterialCount = 9;

/// "floor", "wall", "ceiling", "furniture", "low_object", "target".
std::string_view to_string(Category c);
std::optional<Category> parse_category(std::string_view s);
/// "floor", "concrete", "wall", "wood", "fabric", "skin_clothing", "metal", "plastic", "rubber".
std::string_view to_string(Material m);
std::optional<Material> parse_material(std::string_view s);
/// Comma-separated list of the valid names (for error messages).
std::string category_names();
std::string material_names();

/// [0..1] diffuse (Lambertian) reflectivity at 905 nm, with its source in material.cpp.
float default_reflectivity(Material m);

}  // namespace peral::sim
