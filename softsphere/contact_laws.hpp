#pragma once
// The contact laws the soft engine is built for: a new law is one file and one entry in ContactLaws.
#include <cstddef>
#include <stdexcept>
#include <tuple>

#include "core/scene.hpp"
#include "softsphere/linear_spring_dashpot.hpp"
#include "softsphere/viscoelastic_hertz.hpp"

namespace shaker {

template <class... Laws>
struct LawList {
  static constexpr std::size_t size = sizeof...(Laws);
  using Parameters = std::tuple<typename Laws::Parameters...>;
  template <std::size_t k>
  using Law = std::tuple_element_t<k, std::tuple<Laws...>>;

  static Parameters parameters(const Scene& s) { return {Laws::Parameters::of(s)...}; }
  // The first registered law that the scene asks for.
  static std::size_t index_for(const Scene& s) {
    std::size_t k = 0;
    const bool found = ((Laws::applies(s) || (++k, false)) || ...);
    if (!found) throw std::logic_error("no registered contact law applies to the scene");
    return k;
  }
  template <class L>
  static constexpr std::size_t index_of() {
    std::size_t k = 0;
    const bool found = ((std::is_same_v<L, Laws> || (++k, false)) || ...);
    return found ? k : size;
  }
};

using ContactLaws = LawList<LinearSpringDashpot, ViscoelasticHertz>;

}  // namespace shaker
