#include "edl/terrain/terrain_stack.hpp"

#include <sstream>
#include <stdexcept>
#include <utility>

namespace edl::terrain {

void TerrainStack::Add(std::shared_ptr<const TerrainSource> source) {
  if (!source) throw std::invalid_argument("TerrainStack::Add: source is null");
  sources_.push_back(std::move(source));
}

StackAnswer TerrainStack::QueryWithSource(const TerrainQuery& q) const {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    TerrainAnswer a = sources_[i]->Query(q);
    if (a.valid) return StackAnswer{a, static_cast<int>(i)};
  }
  return StackAnswer{InvalidAnswer(), -1};
}

TerrainAnswer TerrainStack::Query(const TerrainQuery& q) const { return QueryWithSource(q).answer; }

std::string TerrainStack::Describe() const {
  std::ostringstream os;
  os << "TerrainStack[";
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    os << (i ? ", " : "") << i << ": " << sources_[i]->Describe();
  }
  os << "]";
  return os.str();
}

}  // namespace edl::terrain
