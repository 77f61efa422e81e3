#include "odibr/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace odibr {

namespace {

constexpr int kLeafSize = 8;

bool closer(const KdTree::Neighbour& a, const KdTree::Neighbour& b) {
    return a.distance != b.distance ? a.distance < b.distance : a.index < b.index;
}

}  // namespace

KdTree::KdTree(std::vector<Vec3d> points) : m_points(std::move(points)) {
    m_order.resize(m_points.size());
    std::iota(m_order.begin(), m_order.end(), 0);
    if (!m_points.empty()) build(0, int(m_points.size()));
}

int KdTree::build(int begin, int end) {
    const int id = int(m_nodes.size());
    m_nodes.push_back({begin, end, -1, -1, 0, 0.0});
    if (end - begin <= kLeafSize) return id;
    // Split the widest side of the bounding box at the median.
    Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int i = begin; i < end; ++i) {
        lo = lo.cwiseMin(m_points[m_order[i]]);
        hi = hi.cwiseMax(m_points[m_order[i]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(m_order.begin() + begin, m_order.begin() + mid, m_order.begin() + end,
                     [&](int a, int b) { return m_points[a][axis] < m_points[b][axis]; });
    const double split = m_points[m_order[mid]][axis];
    const int left = build(begin, mid);
    const int right = build(mid, end);
    Node& node = m_nodes[id];
    node.left = left;
    node.right = right;
    node.axis = axis;
    node.split = split;
    return id;
}

// `best` holds squared distances while searching, sorted nearest first.
void KdTree::search(int id, const Vec3d& query, int k, std::vector<Neighbour>& best) const {
    const Node& node = m_nodes[id];
    if (node.left < 0) {
        for (int i = node.begin; i < node.end; ++i) {
            const int index = m_order[i];
            const Neighbour candidate{index, (m_points[index] - query).squaredNorm()};
            if (int(best.size()) == k && !closer(candidate, best.back())) continue;
            if (int(best.size()) == k) best.pop_back();
            best.insert(std::upper_bound(best.begin(), best.end(), candidate, closer), candidate);
        }
        return;
    }
    const double offset = query[node.axis] - node.split;
    const int near = offset < 0 ? node.left : node.right;
    const int far = offset < 0 ? node.right : node.left;
    search(near, query, k, best);
    // Points on the splitting plane may sit on either side, so ties are searched too.
    if (int(best.size()) < k || offset * offset <= best.back().distance)
        search(far, query, k, best);
}

std::vector<KdTree::Neighbour> KdTree::nearest(const Vec3d& query, int k) const {
    std::vector<Neighbour> best;
    if (k <= 0 || m_points.empty()) return best;
    best.reserve(std::size_t(k) + 1);
    search(0, query, k, best);
    for (Neighbour& n : best) n.distance = std::sqrt(n.distance);
    return best;
}

double KdTree::kthDistance(const Vec3d& query, int k) const {
    const auto best = nearest(query, k);
    return int(best.size()) < k ? std::numeric_limits<double>::infinity() : best.back().distance;
}

}  // namespace odibr
