#pragma once

// One Boost.Math error policy for the whole module: parameters are validated
// before Boost sees them (so domain errors cannot happen and would be bugs,
// hence they still throw), and quantiles at 0 or 1 return ±∞ instead of
// throwing, because that is the honest value of an unbounded support's end.

#include <boost/math/policies/policy.hpp>

namespace hps::chaos::detail {

using BoostPolicy = boost::math::policies::policy<
    boost::math::policies::overflow_error<boost::math::policies::ignore_error>>;

}  // namespace hps::chaos::detail
