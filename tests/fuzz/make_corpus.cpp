// Writes the checkpoint seed corpus: the model of fuzz_checkpoint.cpp after a few MCS.
#include <cstdio>
#include <filesystem>

#include "cellpotts/model/crawling_cell/output.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  cellpotts::model::simulation_params p;
  p.cell.radius = 4;
  p.cell.lx = p.cell.ly = 12;
  cellpotts::model::simulation sim(p, 5);
  for (int t = 0; t < 30; ++t) sim.step();
  cellpotts::model::write_run_checkpoint(argv[1], sim, {0, cellpotts::io::content_hash_basis, 0.0, "seed = 5\n"});
  return 0;
}
