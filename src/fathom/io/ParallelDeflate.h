#pragma once
// Compression on every core, as pigz does it: the data is cut into blocks of 1 MiB, each block is
// compressed on its own and in parallel with the others, and the results are handed on in order.
// Compressing float voxels one block after another took 7 of the 8 seconds of a command on 256^3.
//
// Gzip (NRRD, .nii.gz): each block is a gzip member (libdeflate, two to three times zlib's speed
// at the same level). A series of members is one valid gzip file: zlib's gzread (ITK, teem),
// nibabel, Python's gzip module and fathom read it whole.
// Zlib (MetaImage .zraw), where members are not allowed: one zlib stream of raw deflate blocks,
// each ended by a sync flush, closed by an empty final block and the Adler-32 of all the data.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace fathom {

class ParallelDeflate {
 public:
  enum class Format { Gzip, Zlib };
  using Consumer = std::function<void(std::span<const uint8_t>)>;

  // `level`: deflate's 1 (fast) .. 9 (best); `what` names the output in errors.
  ParallelDeflate(Format format, int level, Consumer consume, std::string what);
  ~ParallelDeflate();
  ParallelDeflate(const ParallelDeflate&) = delete;
  ParallelDeflate& operator=(const ParallelDeflate&) = delete;

  void write(std::span<const uint8_t> bytes);
  // Compresses what is left and ends the stream; nothing may be written after it.
  void finish();

 private:
  struct Slot;
  void compressPending(bool last);

  Format format_;
  int level_;
  Consumer consume_;
  std::string what_;
  std::vector<uint8_t> pending_;  // up to one block per slot, filled by write()
  std::vector<std::unique_ptr<Slot>> slots_;
  uint32_t adler_ = 1;
  bool started_ = false, finished_ = false, anyBlock_ = false;
};

// One buffer compressed whole (tests, OME-Zarr chunks): the same output as a ParallelDeflate.
std::vector<uint8_t> gzipBytes(std::span<const uint8_t> data, const std::string& what, int level = 6);
std::vector<uint8_t> zlibBytes(std::span<const uint8_t> data, const std::string& what, int level = 6);

}  // namespace fathom
