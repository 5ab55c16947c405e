// The tissue model with 32-bit labels (more than 65 534 cells at once): tissue_impl.hpp's code,
// compiled apart from the 16-bit one (lib/model/tissue.cpp) so that the two build in parallel.
#include "tissue_impl.hpp"

namespace cellpotts::model {

template class tissue<2, std::uint32_t>;
template class tissue<3, std::uint32_t>;

}  // namespace cellpotts::model
