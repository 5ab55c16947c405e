// libFuzzer harness: a checkpoint file read as one process of a distributed run reads its share
// of it (io::checkpoint_archive::read_skipping, io::checkpoint_share: a piece at a time, the
// totals counted from the file's sites) and restored into that process's windowed tissue, whose
// energy is then counted. The seed corpus (tests/fuzz/corpus/checkpoint_share/small.bin) is the checkpoint of
// `cellpotts run` of the model below, 5 MCS. Inputs whose first byte is odd get a valid checksum
// appended by the harness, so that the fuzzer also reaches the checks behind it. Any outcome but
// success, io_error or invalid_argument is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/io/files.hpp"
#include "cellpotts/io/model_state.hpp"
#include "cellpotts/model/model_file.hpp"
#include "cellpotts/model/tissue.hpp"
#include "with_valid_checksum.hpp"

namespace {
constexpr const char* model_text = R"(
[model]
name = "fuzz-share"
[potts]
dimensions = [16, 32]
boundaries = ["periodic", "periodic"]
temperature = 10
copy_order = 2
steps = 5
seed = 1
subdomains = 2
[[cell_types]]
name = "A"
volume = { target = 16, lambda = 2 }
[contact]
order = 2
energies = [["Medium", "A", 16], ["A", "A", 2]]
[[initializers]]
kind = "uniform"
box_min = [0, 0]
box_max = [16, 32]
width = 4
types = ["A"]
[output]
record_every = 5
frame_every = 0
)";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace cp = cellpotts;
  using tissue = cp::model::tissue<2>;
  static const auto m = cp::model::parse_model_toml(model_text, "fuzz-share.toml", ".");
  static const auto path = std::filesystem::temp_directory_path() / ("cellpotts-fuzz-share-" + std::to_string(::getpid()) + ".bin");
  const std::string bytes = with_valid_checksum(data, size);
  cp::io::write_file_atomically(path, bytes);
  try {
    tissue t(m.spec, tissue::window_of(m.spec, 1, 2));
    const cp::io::checkpoint_share<2, std::uint16_t> share(path, tissue::checkpoint_model(), t.lattice());
    t.load(share.archive());
    share.take_sites(t.lattice());
    (void)t.total_energy();  // (a window steps only spread over the run's processes)
    (void)t.cell_count();
  } catch (const cp::io::io_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
