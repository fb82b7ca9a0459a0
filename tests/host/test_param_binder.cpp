// ParamBinder: conversion, choices, required values, duplicates and undeclared keys.
#include <gtest/gtest.h>

#include "param_binder.hpp"

using peral::ConfigError;
using peral::ParamDecl;
using peral::host::ParamBinder;

namespace {

template <class T>
ParamDecl decl(const std::string& key, T& v, bool required = false) {
  ParamDecl d;
  d.key = key;
  d.type = peral::detail::ParamTypeName<T>::value;
  d.doc = "doc of " + key;
  d.required = required;
  d.assign = [&v](const YAML::Node& n) { v = n.as<T>(); };
  return d;
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.key() + ": " + e.what();
  }
  return "";
}

}  // namespace

TEST(ParamBinder, AssignsConfiguredValueAndKeepsDefaultOtherwise) {
  ParamBinder b(YAML::Load("{rate: 7.5}"), true);
  std::vector<ParamDecl> declared;
  double rate = 1, other = 2;
  b.declare(decl("rate", rate), declared);
  b.declare(decl("other", other), declared);
  EXPECT_EQ(rate, 7.5);
  EXPECT_EQ(other, 2);
  EXPECT_EQ(declared.size(), 2u);
}

TEST(ParamBinder, WrongTypeAndBadChoiceNameTheKey) {
  ParamBinder b(YAML::Load("{rate: fast, mode: wild}"), true);
  std::vector<ParamDecl> declared;
  double rate = 1;
  std::string mode = "off";
  EXPECT_EQ(error_of([&] { b.declare(decl("rate", rate), declared); }),
            "rate: expected double, got 'fast'");
  auto d = decl("mode", mode);
  d.choices = {"off", "fixed"};
  EXPECT_EQ(error_of([&] { b.declare(d, declared); }),
            "mode: 'wild' is not valid; valid: off, fixed");
}

TEST(ParamBinder, RequiredOnlyWhenEnforced) {
  std::string path;
  std::vector<ParamDecl> declared;
  EXPECT_EQ(error_of([&] {
              ParamBinder(YAML::Load("{}"), true).declare(decl("path", path, true), declared);
            }),
            "path: missing required value (doc of path)");
  EXPECT_EQ(error_of([&] {
              ParamBinder(YAML::Load("{}"), false).declare(decl("path", path, true), declared);
            }),
            "");
}

TEST(ParamBinder, DuplicateDeclarationAndUndeclaredKeys) {
  ParamBinder b(YAML::Load("{rate: 1, rte: 2}"), true);
  std::vector<ParamDecl> declared;
  double rate = 0;
  b.declare(decl("rate", rate), declared);
  EXPECT_NE(error_of([&] { b.declare(decl("rate", rate), declared); }).find("declared twice"),
            std::string::npos);
  auto e = error_of([&] { b.reject_undeclared(declared, "talker"); });
  EXPECT_EQ(e, "rte: unknown param of type 'talker' (did you mean 'rate'?); valid: rate");
}
