#include "kanedyn/model/description.hpp"

namespace kanedyn::model {

template <typename Range, typename Name>
static int index_of(const Range& items, const std::string& name, Name get) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (get(items[i]) == name) return static_cast<int>(i);
  return -1;
}

int Description::frame_index(const std::string& n) const {
  return index_of(frames, n, [](const Frame& f) { return f.name; });
}
int Description::point_index(const std::string& n) const {
  return index_of(points, n, [](const Point& p) { return p.name; });
}
int Description::body_index(const std::string& n) const {
  return index_of(bodies, n, [](const Body& b) { return b.name; });
}
int Description::speed_index(const std::string& n) const {
  return index_of(speed_names, n, [](const std::string& s) { return s; });
}
int Description::coordinate_index(const std::string& n) const {
  return index_of(coordinate_names, n, [](const std::string& s) { return s; });
}

std::vector<std::size_t> solved_coordinate_indices(const Description& d) {
  std::vector<std::size_t> out;
  if (!d.state) return out;
  for (const auto& name : d.state->solve) {
    const int i = d.coordinate_index(name);
    KANEDYN_THROW_UNLESS(i >= 0, name);  // the loader checks every name under solve:
    out.push_back(static_cast<std::size_t>(i));
  }
  return out;
}

}  // namespace kanedyn::model
