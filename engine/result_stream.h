// The detect graph's serial writer (engine/detect_graph.cpp, node write_results): one open
// results file per shape in flight, fed by messages from the stages. Geodesic blocks and the
// maps of each wave reach the file in order whatever order the parallel jobs finish in, so
// the file is the same for every thread count.
#pragma once

#include <map>
#include <memory>
#include <set>
#include <vector>

#include "engine/shape_state.h"
#include "io/result_file.h"

namespace rsym {

// To the writer: a block of geodesic rows is ready, every block is (the writer then writes the
// rest and hands the shape on to the slippage stage), the new maps of a wave are ready, or the
// shape is finished.
struct WriterMessage {
  enum Kind { kGeodesicRows, kGeodesicsComputed, kGrownMaps, kShapeFinished };
  ShapePtr shape;
  Kind kind = kShapeFinished;
  int block = -1;  // row block, or wave
  std::shared_ptr<const std::vector<GrownMap>> maps;  // kGrownMaps
};

class ResultStreams {
 public:
  // What a message closed: nothing yet, the geodesic table (every row block is in the file, or
  // the shape has failed: either way it goes on), the scale in progress of a several-scale
  // shape (the file stays open for the next one), or the shape (its file committed or abandoned).
  enum class Written { kNothingClosed, kTableClosed, kScaleClosed, kShapeClosed };
  // Writes what the message makes writable; with kShapeFinished also the rest of the shape's
  // scale in progress, then, after its last scale, commits its file, or abandons it (removes the
  // temporary) when the shape has failed. A write failure marks the shape failed. Messages for
  // a closed shape are ignored. Not thread-safe: one serial node calls it.
  Written write(const WriterMessage& message);

 private:
  // Blocks of one stream (geodesic rows, grown maps) reach the file in block order.
  struct BlockOrder {
    std::set<int> ready;
    int next = 0;
  };
  struct OpenFile {
    std::unique_ptr<ResultFileWriter> file;
    BlockOrder rows;
    std::map<int, std::shared_ptr<const std::vector<GrownMap>>> pending_maps;  // by wave
    int next_wave = 0;
    bool discrete_started = false;
    int open_scale = -1;  // the scale whose group the file is writing (-1: no file yet)
  };
  std::map<const ShapeState*, OpenFile> open_;
  std::set<const ShapeState*> closed_;
};

}  // namespace rsym
