#pragma once

/// @file
/// What the conformance suites share (GoogleTest): an assertion on the type *and* the text of
/// an exception (a test asserts on the error's text, not only that something failed), and the
/// parameters and names a provider gets from the host, built the way the host builds them, and
/// test names that end in the name of what is under test.

#include "protoplan/diagnostics.h"
#include "protoplan/params.h"
#include "protoplan/plugin.h"
#include "protoplan/scene_model.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <exception>
#include <string>

/// Expects `statement` to throw `exception_type` (or a type derived from it) whose what() contains
/// `substring`: the call was refused, and the refusal says what was refused. Any other
/// exception, or none, is a failure naming the statement. Non-fatal, like EXPECT_THROW.
#define PROTOPLAN_EXPECT_THROW_MESSAGE(statement, exception_type, substring)             \
    do {                                                                                 \
        const std::string protoplan_expected_ = (substring);                             \
        bool protoplan_thrown_ = false;                                                  \
        try {                                                                            \
            statement;                                                                   \
        } catch (const exception_type& protoplan_e_) {                                   \
            protoplan_thrown_ = true;                                                    \
            EXPECT_NE(std::string(protoplan_e_.what()).find(protoplan_expected_),        \
                      std::string::npos)                                                 \
                << #statement " threw " #exception_type " \"" << protoplan_e_.what()     \
                << "\", which does not say \"" << protoplan_expected_ << "\"";           \
        } catch (const std::exception& protoplan_e_) {                                   \
            protoplan_thrown_ = true;                                                    \
            ADD_FAILURE() << #statement " threw another type than " #exception_type ": " \
                          << protoplan_e_.what();                                        \
        } catch (...) {                                                                  \
            protoplan_thrown_ = true;                                                    \
            ADD_FAILURE() << #statement " threw something that is not a std::exception"; \
        }                                                                                \
        if (!protoplan_thrown_)                                                          \
            ADD_FAILURE() << #statement " threw nothing; expected " #exception_type;     \
    } while (false)

namespace protoplan::testing {

/// The names a study defines, from a hand-built model: every robot, and every body (for
/// RobotName / BodyName parameters).
inline sdk::NameContext namesOf(const sdk::SceneModel& model) {
    sdk::NameContext names;
    for (const auto& r : model.robots) names.robots.push_back(r.name);
    for (const auto& b : model.bodies) names.bodies.push_back(b.name);
    return names;
}

/// `given` checked against `provider`'s declared parameters as the host checks a study's
/// component (defaults filled in, "name" and "type" reserved for the host). Problems go to
/// `diag`; the values are only meaningful when it holds no error.
inline sdk::ParamValues resolvedParams(const sdk::Provider& provider, const nlohmann::json& given,
                                       const sdk::NameContext* names, sdk::Diagnostics& diag) {
    const sdk::ProviderInfo info = provider.info();
    const nlohmann::json object = given.is_null() ? nlohmann::json::object() : given;
    return sdk::resolveParams(
        info.parameters, object, "", {"name", "type"}, names,
        std::string(sdk::kindName(provider.kind())) + " \"" + info.name + "\"", diag);
}

/// A test-name suffix from the name of what is under test ("articulated (free base)" ->
/// "articulated_free_base"): GoogleTest allows letters, digits and '_' only.
inline std::string testNameFor(const std::string& name) {
    std::string out;
    for (char c : name) {
        const bool keep =
            (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
        if (keep)
            out += c;
        else if (!out.empty() && out.back() != '_')
            out += '_';
    }
    while (!out.empty() && out.back() == '_') out.pop_back();
    return out.empty() ? "unnamed" : out;
}

}  // namespace protoplan::testing

/// The name generator the conformance macros pass to INSTANTIATE_TEST_SUITE_P: the test names
/// end in the name of what is under test, not in its index.
#define PROTOPLAN_CONFORMANCE_TEST_NAME \
    [](const auto& info) { return ::protoplan::testing::testNameFor(info.param.name); }
