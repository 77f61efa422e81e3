#pragma once
// A static k-d tree over 3-D points for k-nearest-neighbour queries: the player's choice of
// extension cameras per pose and the coverage checks. A query's cost grows with log(n), not n.

#include <cstddef>
#include <vector>

#include "odibr/geometry.h"

namespace odibr {

class KdTree {
  public:
    KdTree() = default;
    explicit KdTree(std::vector<Vec3d> points);

    struct Neighbour {
        int index;        // into the points given to the constructor
        double distance;  // Euclidean
    };
    // The min(k, size()) nearest points, nearest first; equal distances by lower index, so the
    // answer does not depend on how the tree was built.
    [[nodiscard]] std::vector<Neighbour> nearest(const Vec3d& query, int k) const;
    // Distance to the k-th nearest point (infinity when there are fewer than k points).
    [[nodiscard]] double kthDistance(const Vec3d& query, int k) const;

    [[nodiscard]] std::size_t size() const { return m_points.size(); }
    [[nodiscard]] const Vec3d& point(int index) const { return m_points[index]; }

  private:
    struct Node {
        int begin, end;   // range of m_order
        int left, right;  // child nodes, −1 for a leaf
        int axis;
        double split;
    };
    int build(int begin, int end);
    void search(int node, const Vec3d& query, int k, std::vector<Neighbour>& best) const;

    std::vector<Vec3d> m_points;
    std::vector<int> m_order;
    std::vector<Node> m_nodes;
};

}  // namespace odibr
