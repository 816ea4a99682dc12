#pragma once
// What the renderer (and any other consumer) samples: the processed scalar field of one channel,
// stored densely over the volume's grid but possibly computed lazily, brick by brick.
//
// Contract: before reading values in a box, call ensure(box) (thread-safe; bricks that two threads
// want at once are computed once). After ensure returns, values() is valid inside that box and
// stays valid for the field's lifetime. A fully materialized field (reconstruct mode) makes
// ensure() a cheap no-op.
#include <memory>
#include <span>

#include "fathom/volume/Grid.h"

namespace fathom {

class Field {
 public:
  virtual ~Field() = default;
  virtual const Grid& grid() const = 0;
  // Edge length of the bricks ensure() works in (a power of two).
  virtual int brickSize() const = 0;
  virtual void ensure(const Box& region) = 0;
  // The same, told that the caller will probably want `likely` soon (a ray caster: anywhere in
  // the volume), so that upstream work is done for it in one go, not piece by piece.
  virtual void ensure(const Box& region, const Box& likely) { ensure(region); }
  // Whether the brick with index `brick` (in brick units) has been computed.
  virtual bool isComputed(Index3 brick) const = 0;
  virtual std::span<const float> values() const = 0;
  // A conservative value range over `region` without computing anything (what lets the renderer
  // skip space it can prove empty before it is computed); false when none is known.
  virtual bool bound(const Box& region, float& minimum, float& maximum) const { return false; }
};

// A field over values that already exist (a loaded channel or a reconstructed result).
class DenseField final : public Field {
 public:
  DenseField(Grid grid, std::shared_ptr<const std::vector<float>> values, int brickSize = 32)
      : grid_(std::move(grid)), values_(std::move(values)), brickSize_(brickSize) {}
  const Grid& grid() const override { return grid_; }
  int brickSize() const override { return brickSize_; }
  void ensure(const Box&) override {}
  void ensure(const Box&, const Box&) override {}
  bool isComputed(Index3) const override { return true; }
  std::span<const float> values() const override { return *values_; }

 private:
  Grid grid_;
  std::shared_ptr<const std::vector<float>> values_;
  int brickSize_;
};

}  // namespace fathom
