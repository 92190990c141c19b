// The progress line's texts (engine/progress.h), without timing: each stage names its own unit
// of work, region growing counts samples against the growth budget, durations and the batch
// ETA (the work left over the measured rate, not the elapsed time).
#include <catch2/catch.hpp>

#include "engine/progress.h"
#include "engine/shape_state.h"

using namespace rsym;

TEST_CASE("progress: each stage reports its own unit of work", "[progress]") {
  ShapeProgress p;
  p.samples = 5048;
  CHECK(stage_progress_text(p) == "waiting");
  p.stage = kStageGeodesics;
  p.rows_done = 1280;
  CHECK(stage_progress_text(p) == "geodesics 1280/5048 rows");
  p.stage = kStageSlippage;
  p.disks_done = 512;
  CHECK(stage_progress_text(p) == "slippage 512/5048 disks");
  p.stage = kStageCandidates;
  p.non_slippable = 330;
  CHECK(stage_progress_text(p) == "candidates: choosing among 330 non-slippable samples");
  p.candidate_step = 1;
  p.candidate_done = 40;
  p.candidate_total = 410;
  CHECK(stage_progress_text(p) == "candidates: describing 40/410 disks");
  p.candidate_step = 2;
  CHECK(stage_progress_text(p) == "candidates: matching 40/410 sources");
  p.candidate_step = 3;
  CHECK(stage_progress_text(p) == "candidates: aligning 40/410 kept pairs");
  p.stage = kStageRegionGrowing;
  p.seeds = 864;
  p.seeds_grown = 61;
  p.samples_grown = 61518;
  p.max_grown_samples = 250000;
  p.maps_kept = 42;
  CHECK(stage_progress_text(p) == "region_growing 61518/250000 samples grown, 61/864 seeds, 42 maps kept");
  p.seeds_explained = 16;
  p.max_grown_samples = 0;  // no budget
  CHECK(stage_progress_text(p) == "region_growing 61518 samples grown, 61/864 seeds (16 explained), 42 maps kept");
  p.stage = kStageSymmetryMaps;
  CHECK(stage_progress_text(p) == "symmetry_maps: merging from 42 partial maps");
  p.regrowth_limit = 16;
  p.regrowths_done = 5;
  p.regrown_samples = 20480;
  CHECK(stage_progress_text(p) == "symmetry_maps: 5/16 maps regrown (20480 samples), from 42 partial maps");
  p.assembling = true;
  CHECK(stage_progress_text(p) == "symmetry_maps: merging and measuring from 42 partial maps");
  p.stage = kStageEmbedding;
  p.pairs = 212238;
  CHECK(stage_progress_text(p) == "embedding 212238 pairs over 5048 samples");
  p.stage = kStageWrite;
  CHECK(stage_progress_text(p) == "writing");
  for (int stage = kStageRead; stage <= kStageSample; ++stage) {
    p.stage = stage;
    CHECK(stage_progress_text(p).find(stage == kStageSample ? "sampling" : "the mesh") != std::string::npos);
  }
}

TEST_CASE("progress: a shape's snapshot reads its live counters", "[progress]") {
  ShapeJob job;
  job.parameters.max_grown_samples = 1000;
  ShapeState shape(job);
  shape.current_stage = kStageRegionGrowing;
  shape.rows_done = 7;
  shape.progress.samples = 9;
  shape.progress.seeds = 5;
  shape.progress.seeds_grown = 2;
  shape.progress.samples_grown = 300;
  shape.progress.maps_kept = 1;
  const ShapeProgress p = shape_progress(shape);
  CHECK(p.stage == kStageRegionGrowing);
  CHECK(p.rows_done == 7);
  CHECK(p.samples == 9);
  CHECK(p.max_grown_samples == 1000);
  CHECK(stage_progress_text(p) == "region_growing 300/1000 samples grown, 2/5 seeds, 1 maps kept");
  shape.current_stage = kStageSymmetryMaps;
  shape.progress.regrowth_limit = 3;
  shape.progress.regrowths_done = 1;
  shape.progress.regrown_samples = 40;
  CHECK(stage_progress_text(shape_progress(shape)) == "symmetry_maps: 1/3 maps regrown (40 samples), from 1 partial maps");
  shape.current_stage = kStageCandidates;
  shape.progress.candidates.step = 3;
  shape.progress.candidates.done = 8;
  shape.progress.candidates.total = 12;
  CHECK(stage_progress_text(shape_progress(shape)) == "candidates: aligning 8/12 kept pairs");
}

TEST_CASE("progress: durations", "[progress]") {
  CHECK(format_duration(0) == "0s");
  CHECK(format_duration(-3) == "0s");
  CHECK(format_duration(44.6) == "45s");
  CHECK(format_duration(185) == "3m05s");
  CHECK(format_duration(2 * 3600 + 7 * 60 + 20) == "2h07m");
}

TEST_CASE("progress: the batch ETA is the work left over the measured rate", "[progress]") {
  // No rate before a shape has closed, nothing left once all have.
  CHECK_FALSE(batch_eta_seconds(4, 0, 100, 0, {50, 50}));
  CHECK_FALSE(batch_eta_seconds(4, 4, 100, 25, {}));
  // One of two shapes closed after 100 s, the other in flight as long: almost done, so the ETA
  // is a tenth of a shape at one shape per 100 s, not the elapsed 100 s.
  CHECK(*batch_eta_seconds(2, 1, 100, 100, {100}) == Approx(10));
  // 2 of 10 closed in 60 s (a shape takes 50 s), two in flight for 10 s and 20 s: 7.4 shapes
  // left at 2 shapes per 60 s.
  CHECK(*batch_eta_seconds(10, 2, 60, 50, {10, 20}) == Approx(7.4 * 30));
  // Without shapes in flight it is the shapes left over the rate.
  CHECK(*batch_eta_seconds(5, 1, 30, 30, {}) == Approx(120));
}
