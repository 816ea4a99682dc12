#pragma once
// One step of an image-based transfer function: an intensity table (pointwise), a neighborhood
// function (needs a halo of `radius()` voxels), or an operation that needs its whole input once
// (equalize's CDF). The engine (pipeline/) decides where and when compute() runs; an operation
// only knows how to turn an input block into an output block.
#include <memory>
#include <string>
#include <vector>

#include "fathom/ops/IntensityTable.h"
#include "fathom/ops/Parameter.h"
#include "fathom/volume/Block.h"
#include "fathom/volume/Grid.h"

namespace fathom {

enum class OperationKind { IntensityTable, Neighborhood, Iterative, Global };
std::string_view toString(OperationKind kind);

struct OperationInfo {
  std::string name;  // stable, used in JSON and on the command line
  OperationKind kind = OperationKind::Neighborhood;
  std::string help;  // one line
  std::vector<ParamSpec> params;
};

// What an operation may know of the volume the chain started from.
struct SourceInfo {
  Grid grid;
  double min = 0, max = 0;  // value range of the source volume (window, threshold)
};

class Operation {
 public:
  virtual ~Operation() = default;

  virtual const OperationInfo& info() const = 0;
  const ParamSet& params() const { return params_; }

  // Halo: compute() needs input values up to this many voxels beyond its output box on each side.
  virtual Index3 radius() const { return {0, 0, 0}; }

  // Pointwise operations map each value on its own; the engine folds consecutive ones and
  // calls mapValue instead of compute.
  virtual bool isPointwise() const { return false; }
  virtual float mapValue(float value) const { return value; }
  // A pointwise operation's mapping as a piecewise-linear table (equal to mapValue for every
  // float input), so the engine can fold consecutive tables with IntensityTable::compose.
  // Equalize has one only after prepare(). Non-pointwise operations return the identity.
  virtual IntensityTable intensityTable() const { return {}; }

  // Operations whose result depends on statistics of the whole input (equalize) return true; the
  // engine then calls prepare() once with the whole input before any compute().
  virtual bool needsWholeInput() const { return false; }
  virtual void prepare(const ConstBlock& wholeInput) {}

  // Conservative bounds of the output where every input value compute() reads lies in [low, high]
  // (finite, low <= high), so the engine can prove a region uninteresting (all transparent, say)
  // without computing it. Pointwise steps answer through their table (not those whose table
  // depends on their whole input, such as equalize); smoothing and order filters keep [low, high];
  // others that cannot say return unbounded(). Overrides may be exact in real arithmetic: the engine widens the final bound by a
  // margin for float rounding.
  virtual ValueBound outputBound(ValueBound input) const {
    if (isPointwise() && !needsWholeInput()) return intensityTable().bound(input);
    return ValueBound::unbounded();
  }

  // Writes output.box. Precondition: input.box == output.box.grown(radius()) clipped to the volume.
  // Samples outside the volume take the value of the nearest voxel (clamp to edge), which is the
  // same as clamping indices to input.box; so a brick and the whole volume give identical values.
  virtual void compute(const ConstBlock& input, const Block& output) const = 0;

 protected:
  ParamSet params_;
};

using OperationPtr = std::shared_ptr<const Operation>;

}  // namespace fathom
