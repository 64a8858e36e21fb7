#include "ref/scene/scene.h"

#include "ref/io/error.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace ohref::ref {

void requireDecoded(const Texture& t) {
    if (!t.undecodable.empty()) throw InputError(t.undecodable);
}

float Animation::duration() const {
    float end = 0.0f;
    for (const AnimationSampler& s : samplers)
        if (!s.input.empty()) end = std::max(end, s.input.back());
    return end;
}

int Scene::findAnimation(const std::string& name) const {
    for (std::size_t i = 0; i < animations.size(); ++i)
        if (animations[i].name == name) return static_cast<int>(i);
    return -1;
}

int Scene::findNode(const std::string& name) const {
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return static_cast<int>(i);
    return -1;
}

glm::mat4 trsMatrix(const glm::vec3& translation, const glm::quat& rotation, const glm::vec3& scale) {
    const glm::mat4 t = glm::translate(glm::mat4(1.0f), translation);
    const glm::mat4 r = glm::mat4_cast(rotation);
    const glm::mat4 s = glm::scale(glm::mat4(1.0f), scale);
    return t * r * s;
}

glm::mat4 localMatrix(const Node& node) {
    return node.matrix ? *node.matrix : trsMatrix(node.translation, node.rotation, node.scale);
}

}  // namespace ohref::ref
