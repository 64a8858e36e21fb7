#include "ref/scene/lod.h"

#include <algorithm>
#include <vector>

namespace ohref::ref {

namespace {

// `root` and its descendants, depth first in children order.
std::vector<int> subtree(const Scene& scene, int root) {
    std::vector<int> out, stack{root};
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        out.push_back(n);
        const std::vector<int>& children = scene.nodes[n].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
    }
    return out;
}

}  // namespace

int lodGroupCount(const Scene& scene) {
    return static_cast<int>(std::count_if(scene.nodes.begin(), scene.nodes.end(), [](const Node& n) { return !n.lodLevels.empty(); }));
}

void selectLod(Scene& scene, int level) {
    for (std::size_t g = 0; g < scene.nodes.size(); ++g) {
        const std::vector<int> levels = scene.nodes[g].lodLevels;
        if (levels.empty()) continue;
        const int group = static_cast<int>(g);
        const int chosen = level <= 0 ? group : levels[static_cast<std::size_t>(std::min<int>(level, static_cast<int>(levels.size())) - 1)];
        std::vector<int> all{group};
        all.insert(all.end(), levels.begin(), levels.end());
        for (int l : all) {
            if (l == chosen) continue;
            for (int n : subtree(scene, l)) scene.nodes[n].mesh = -1, scene.nodes[n].weights.clear();
        }
        if (chosen != group) {
            // The drawn level stands where the group node stands.
            const int parent = scene.nodes[g].parent;
            scene.nodes[chosen].parent = parent;
            if (parent >= 0) {
                std::vector<int>& siblings = scene.nodes[parent].children;
                siblings.insert(std::find(siblings.begin(), siblings.end(), group) + 1, chosen);
            } else if (const auto at = std::find(scene.roots.begin(), scene.roots.end(), group); at != scene.roots.end()) {
                scene.roots.insert(at + 1, chosen);
            }
        }
        for (int n : subtree(scene, chosen))
            if (scene.nodes[n].mesh >= 0) scene.nodes[n].lodGroup = group;
        scene.nodes[g].lodLevels.clear();
        for (int l : levels) scene.nodes[l].lodLevels.clear();
    }
}

}  // namespace ohref::ref
