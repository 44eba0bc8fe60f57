// Fields declared once: how an options struct or a report lists its members
// so that validation, the CLI flags, the JSON echo and the Python keyword
// arguments all come from one declaration (DESIGN.md "each option is
// declared once").
//
// A described type has a static member template `fields` that names each
// member exactly once, with its range, unit, help and paper reference:
//
//   struct PoissonOptions {
//     int depth = 8;  // the default lives here, nowhere else
//     template <class Self, class V> static void fields(Self& s, V& v) {
//       v("depth", s.depth, {.min = 5, .max = 12, .help = "octree depth",
//                             .ref = "Chen et al. sec. 4.3", .flag = "poisson-depth"});
//     }
//     void validate() const { validate_fields(*this, "poisson"); }
//   };
//
// `Self` is the struct or its const form, so one list serves readers
// (validation, JSON, help) and writers (flags, JSON/Python input). A member
// that is itself described (a nested options struct) is listed the same way;
// its fields get dotted paths ("chen.poisson.depth").
//
// Leaf types: bool, integers, floating point, enums with EnumNames, strings,
// std::optional of those (unset = "auto": the help says what auto means),
// std::array of numbers and Eigen's fixed-size vectors.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace hairfab {

// What one declaration says about a field besides its name and default.
struct FieldInfo {
  // Inclusive range; a floating-point field must also be finite unless
  // `allow_infinite`. `min_exclusive`: the lower bound itself is excluded
  // ("> 0"); `max_exclusive` likewise the upper one ("in (0, 170)").
  std::optional<double> min;
  std::optional<double> max;
  bool min_exclusive = false;
  bool max_exclusive = false;
  bool allow_infinite = false;
  // Unit of the value: "mm" (at print size; the CLI takes 3mm, 0.3cm, 3),
  // "deg", "px", "s", "" (none; a fraction, a count or the data's unit).
  std::string_view unit;
  std::string_view help;  // one sentence, shown in --help and the docs
  std::string_view ref;   // paper and section/equation, when the default is a paper's
  // CLI flag name without dashes ("poisson-depth"); empty: reachable only
  // as --set PATH=VALUE; several names separated by commas ("o,output").
  std::string_view flag;
};

// Names of an enum's values, for the CLI, JSON and Python. Specialise:
//   template <> struct EnumNames<PrintableMethod> {
//     static constexpr std::array<std::pair<PrintableMethod, std::string_view>, 4> kNames{{...}};
//   };
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::kNames; };

template <NamedEnum E>
std::string_view enum_name(E value) {
  for (const auto& [v, name] : EnumNames<E>::kNames)
    if (v == value) return name;
  return "?";
}

template <NamedEnum E>
std::optional<E> parse_enum(std::string_view name) {
  for (const auto& [v, n] : EnumNames<E>::kNames)
    if (n == name) return v;
  return std::nullopt;
}

// "chen, wrap, voxel or sdf".
template <NamedEnum E>
std::string enum_choices() {
  std::string s;
  const auto& names = EnumNames<E>::kNames;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += names[i].second;
  }
  return s;
}

namespace detail {
// A visitor that accepts anything: lets a concept ask whether T::fields exists.
struct AnyFieldVisitor {
  template <class T>
  void operator()(std::string_view, T&, const FieldInfo& = {}) {}
};
}  // namespace detail

template <class T>
concept Described = requires(std::remove_const_t<T>& t, detail::AnyFieldVisitor& v) {
  std::remove_const_t<T>::fields(t, v);
};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
struct IsNumberArray : std::false_type {};
template <class T, std::size_t N>
struct IsNumberArray<std::array<T, N>> : std::bool_constant<std::is_arithmetic_v<T>> {};
// Eigen's fixed-size vectors (Vector3f colours, Vector3d directions), told by
// their traits so that util need not include Eigen.
template <class T>
concept FixedSizeEigenVector = requires {
  T::SizeAtCompileTime;
  T::IsVectorAtCompileTime;
  typename T::Scalar;
} && (T::IsVectorAtCompileTime != 0) && (T::SizeAtCompileTime > 0) && std::is_arithmetic_v<typename T::Scalar>;
template <FixedSizeEigenVector T>
struct IsNumberArray<T> : std::true_type {};

// The number of elements of a number array type.
template <class T>
inline constexpr std::size_t kNumberArraySize = 0;
template <class T, std::size_t N>
inline constexpr std::size_t kNumberArraySize<std::array<T, N>> = N;
template <FixedSizeEigenVector T>
inline constexpr std::size_t kNumberArraySize<T> = static_cast<std::size_t>(T::SizeAtCompileTime);

// A scalar a field may hold (directly or inside std::optional).
template <class T>
concept FieldScalar = std::is_arithmetic_v<T> || NamedEnum<T> || std::same_as<T, std::string> ||
                      IsNumberArray<T>::value;

// Calls fn(path, value, info) for every leaf of a described object, in
// declaration order, with dotted paths below `prefix` ("" for none).
// `value` is a reference into `object` (const when `object` is).
template <class T, class Fn>
  requires Described<T>
void for_each_field(T& object, Fn&& fn, const std::string& prefix = "") {
  auto visit = [&](std::string_view name, auto& member, const FieldInfo& info = {}) {
    const std::string path = prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
    using M = std::remove_cvref_t<decltype(member)>;
    if constexpr (Described<M>) {
      for_each_field(member, fn, path);
    } else {
      fn(path, member, info);
    }
  };
  std::remove_const_t<T>::fields(object, visit);
}

}  // namespace hairfab
