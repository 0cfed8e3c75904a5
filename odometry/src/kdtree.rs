//! A static 3-d tree for the k nearest neighbours of the previous sweep's
//! features (scan-to-scan matching).

use nalgebra::Vector3;

pub struct KdTree {
    points: Vec<Vector3<f64>>,
    /// Implicit balanced tree over a permutation of the points: the median
    /// of each range is its node, split on the axis `depth % 3`.
    order: Vec<u32>,
}

impl KdTree {
    pub fn new(points: Vec<Vector3<f64>>) -> KdTree {
        let mut order: Vec<u32> = (0..points.len() as u32).collect();
        build(&points, &mut order, 0);
        KdTree { points, order }
    }

    pub fn point(&self, i: usize) -> &Vector3<f64> {
        &self.points[i]
    }

    /// Indices and squared distances of the `k` nearest points within
    /// `max_dist2`, nearest first.
    pub fn nearest(&self, q: &Vector3<f64>, k: usize, max_dist2: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        if k == 0 {
            return;
        }
        self.search(q, k, max_dist2, 0, self.order.len(), 0, out);
    }

    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        q: &Vector3<f64>,
        k: usize,
        max_dist2: f64,
        lo: usize,
        hi: usize,
        depth: usize,
        out: &mut Vec<(usize, f64)>,
    ) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let idx = self.order[mid] as usize;
        let p = &self.points[idx];
        let d2 = (p - q).norm_squared();
        let bound = |out: &Vec<(usize, f64)>| {
            if out.len() < k {
                max_dist2
            } else {
                out[out.len() - 1].1
            }
        };
        if d2 < bound(out) {
            let pos = out.partition_point(|e| e.1 <= d2);
            out.insert(pos, (idx, d2));
            out.truncate(k);
        }
        let axis = depth % 3;
        let diff = q[axis] - p[axis];
        let (near, far) = if diff < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
        self.search(q, k, max_dist2, near.0, near.1, depth + 1, out);
        if diff * diff < bound(out) {
            self.search(q, k, max_dist2, far.0, far.1, depth + 1, out);
        }
    }
}

fn build(points: &[Vector3<f64>], order: &mut [u32], depth: usize) {
    if order.len() <= 1 {
        return;
    }
    let axis = depth % 3;
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        points[a as usize][axis].total_cmp(&points[b as usize][axis]).then(a.cmp(&b))
    });
    let (left, right) = order.split_at_mut(mid);
    build(points, left, depth + 1);
    build(points, &mut right[1..], depth + 1);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let mut x = 12345u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 10_000) as f64 / 100.0
        };
        let pts: Vec<Vector3<f64>> = (0..2000).map(|_| Vector3::new(rnd(), rnd(), rnd() / 10.0)).collect();
        let tree = KdTree::new(pts.clone());
        let mut out = Vec::new();
        for _ in 0..200 {
            let q = Vector3::new(rnd(), rnd(), rnd() / 10.0);
            tree.nearest(&q, 5, 25.0, &mut out);
            let mut brute: Vec<(usize, f64)> =
                pts.iter().enumerate().map(|(i, p)| (i, (p - q).norm_squared())).filter(|e| e.1 < 25.0).collect();
            brute.sort_by(|a, b| a.1.total_cmp(&b.1));
            brute.truncate(5);
            assert_eq!(out.iter().map(|e| e.1).collect::<Vec<_>>(), brute.iter().map(|e| e.1).collect::<Vec<_>>());
        }
    }
}
