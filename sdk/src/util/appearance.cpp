#include "protoplan/util/appearance.h"

namespace protoplan::sdk {

std::vector<ParamSpec> appearanceSpecs() {
    return {param("color", ParamType::Vec3, "linear RGB in [0, 1]").optional(),
            param("material", ParamType::Object, "{specular, shininess, opacity} for pictures").optional()};
}

std::array<float, 4> colorFrom(const ParamValues& v, const std::string& ptr, std::array<float, 4> dflt, Diagnostics& diag) {
    if (!v.has("color")) return dflt;
    const auto c = vec3FromJson(v.get("color"));
    if (!c) return dflt;
    if ((c->array() < 0).any() || (c->array() > 1).any()) {
        diag.error(childPointer(ptr, "color"), "colour components must be in [0, 1], got " + v.get("color").dump());
        return dflt;
    }
    return {float(c->x()), float(c->y()), float(c->z()), 1.0f};
}

void applyMaterial(const ParamValues& v, const std::string& ptr, Body& body, Diagnostics& diag) {
    if (!v.has("material") || !v.get("material").is_object()) return;
    const int before = diag.errorCount();
    const auto m = resolveParams(
        {param("specular", ParamType::Double, "highlight strength").withDefault(double(body.material.specular)).range(0, 1),
         param("shininess", ParamType::Double, "highlight exponent: higher is sharper").withDefault(double(body.material.shininess)).range(1, 512),
         param("opacity", ParamType::Double, "1 opaque, 0 invisible").withDefault(1.0).range(0, 1)},
        v.get("material"), childPointer(ptr, "material"), {}, nullptr, "material", diag);
    if (diag.errorCount() != before) return;
    body.material.specular = float(m.getDouble("specular"));
    body.material.shininess = float(m.getDouble("shininess"));
    body.color[3] = float(m.getDouble("opacity"));
}

}  // namespace protoplan::sdk
