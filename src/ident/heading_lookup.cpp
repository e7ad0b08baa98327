#include "twinsight/ident/heading_lookup.hpp"

namespace twinsight::ident {

HeadingLookup::~HeadingLookup() = default;

}  // namespace twinsight::ident
