// libFuzzer harness: a checkpoint file (io/checkpoint.hpp, sections of io/model_state.hpp and the
// crawling cell's), restored into the model it was written for (the seed corpus: a small cell, tests/fuzz/corpus/checkpoint).
// Inputs whose first byte is odd get a valid checksum appended by the harness, so that the
// fuzzer also reaches the field checks behind the checksum. Any outcome but success,
// io_error or invalid_argument is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/model/crawling_cell/simulation.hpp"
#include "with_valid_checksum.hpp"

namespace {
cellpotts::model::simulation_params corpus_model() {
  cellpotts::model::simulation_params p;
  p.cell.radius = 4;
  p.cell.lx = p.cell.ly = 12;
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = with_valid_checksum(data, size);
  try {
    const auto a = cellpotts::io::checkpoint_archive::decode(bytes, "fuzz.bin", cellpotts::model::simulation::checkpoint_model);
    cellpotts::model::simulation sim(corpus_model(), 1);
    sim.restore(a);
    sim.step();
  } catch (const cellpotts::io::io_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
