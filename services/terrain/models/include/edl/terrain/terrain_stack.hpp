// Ordered list of terrain sources: the first valid answer wins, e.g. a DEM
// over a sphere as fallback.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "edl/terrain/terrain_source.hpp"

namespace edl::terrain {

struct StackAnswer {
  TerrainAnswer answer;  // invalid if no source answered
  int source_index{-1};  // index (in Add order) of the source that answered, -1 if none
};

class TerrainStack final : public TerrainSource {
 public:
  // Appends a source at lowest priority. Throws std::invalid_argument if null.
  void Add(std::shared_ptr<const TerrainSource> source);

  StackAnswer QueryWithSource(const TerrainQuery& q) const;
  TerrainAnswer Query(const TerrainQuery& q) const override;
  std::string Describe() const override;

  std::size_t size() const { return sources_.size(); }
  const TerrainSource& source(std::size_t i) const { return *sources_.at(i); }

 private:
  std::vector<std::shared_ptr<const TerrainSource>> sources_;
};

}  // namespace edl::terrain
