//! Plan layout of a network for drawing: sections chained end to end from the first node, so
//! a line drawn from its section files forms its real plan shape even though every section's
//! geometry starts at its own origin.
//!
//! Breadth-first from the first node (at the origin, heading 0): a section leaving a placed
//! node is turned and moved so that it starts there with the heading the line has at that
//! node; a section arriving at a placed node (its `to` placed first) is laid backwards from
//! it. Each node takes the heading of the first section that reaches it. Where sections close
//! a loop the chained ends need not meet exactly (the files do not say where nodes are);
//! parts not connected to the first node are laid out from their own first node, shifted
//! below the drawing so far.

use std::collections::VecDeque;

use petgraph::graph::NodeIndex;

use super::graph::Network;
use super::pieces::Piece;

/// Step of the drawn polylines, m (finer for short sections, see [`plan_layout`]).
const DRAW_STEP_M: f64 = 2.0;

/// A section drawn in the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPlan {
    pub section: usize,
    /// Polyline, m.
    pub points: Vec<(f64, f64)>,
    /// Arcs with their signed radius (m) and the position of their middle.
    pub arcs: Vec<(f64, f64, f64)>,
}

/// The whole plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanLayout {
    pub sections: Vec<SectionPlan>,
    /// Position of every node, m (in node order).
    pub nodes: Vec<(f64, f64)>,
}

#[derive(Clone, Copy)]
struct Pose {
    x: f64,
    y: f64,
    heading: f64,
}

/// Lays the network out in the plane.
pub fn plan_layout(network: &Network) -> PlanLayout {
    let n = network.graph().node_count();
    let mut poses: Vec<Option<Pose>> = vec![None; n];
    let mut drawn = vec![false; network.sections().len()];
    let mut sections = Vec::new();
    let mut next_origin_y = 0.0;
    for seed in 0..n {
        if poses[seed].is_some() {
            continue;
        }
        let min_y = sections
            .iter()
            .flat_map(|s: &SectionPlan| s.points.iter().map(|p| p.1))
            .fold(next_origin_y, f64::min);
        poses[seed] = Some(Pose {
            x: 0.0,
            y: if sections.is_empty() {
                0.0
            } else {
                min_y - 200.0
            },
            heading: 0.0,
        });
        next_origin_y = min_y - 200.0;
        let mut queue = VecDeque::from([NodeIndex::new(seed)]);
        while let Some(node) = queue.pop_front() {
            let pose = poses[node.index()].expect("queued nodes are placed");
            for (i, s) in network.sections().iter().enumerate() {
                if drawn[i] || (s.from != node && s.to != node) {
                    continue;
                }
                let forward = s.from == node;
                let plan = place_section(network, i, pose, forward);
                drawn[i] = true;
                let other = if forward { s.to } else { s.from };
                if poses[other.index()].is_none() {
                    let end = end_pose(network, i, pose, forward);
                    poses[other.index()] = Some(end);
                    queue.push_back(other);
                }
                sections.push(plan);
            }
        }
    }
    let nodes = poses
        .iter()
        .map(|p| p.map_or((0.0, 0.0), |p| (p.x, p.y)))
        .collect();
    PlanLayout { sections, nodes }
}

/// The section's own points (its file frame), sampled.
fn own_points(network: &Network, i: usize) -> Vec<(f64, f64, f64)> {
    let g = &network.section(i).geometry;
    let step = DRAW_STEP_M.min(g.length_m() / 50.0).max(1e-3);
    g.sample(step)
        .iter()
        .map(|p| (p.x_m, p.y_m, p.heading_rad))
        .collect()
}

/// Maps own-frame points so that the anchor (start if `forward`, else end) sits at `pose`
/// with the line's heading there (reversed for a backwards section).
fn transform(
    points: &[(f64, f64, f64)],
    pose: Pose,
    forward: bool,
) -> impl Fn((f64, f64)) -> (f64, f64) + '_ {
    let anchor = if forward {
        points[0]
    } else {
        points[points.len() - 1]
    };
    let own_heading = if forward {
        anchor.2
    } else {
        anchor.2 + std::f64::consts::PI
    };
    let turn = pose.heading - own_heading;
    let (sin, cos) = turn.sin_cos();
    move |(x, y)| {
        let (dx, dy) = (x - anchor.0, y - anchor.1);
        (pose.x + cos * dx - sin * dy, pose.y + sin * dx + cos * dy)
    }
}

fn place_section(network: &Network, i: usize, pose: Pose, forward: bool) -> SectionPlan {
    let own = own_points(network, i);
    let map = transform(&own, pose, forward);
    let points = own.iter().map(|p| map((p.0, p.1))).collect();
    let g = &network.section(i).geometry;
    let arcs = network
        .section(i)
        .pieces()
        .iter()
        .filter(|p: &&Piece| p.curvature_per_m != 0.0 && is_arc(network, i, p))
        .filter_map(|p| {
            let mid = g.point(p.s_start_m + 0.5 * p.length_m).ok()?;
            let (x, y) = map((mid.x_m, mid.y_m));
            Some((x, y, 1.0 / p.curvature_per_m))
        })
        .collect();
    SectionPlan {
        section: i,
        points,
        arcs,
    }
}

fn is_arc(network: &Network, i: usize, p: &Piece) -> bool {
    network
        .section(i)
        .geometry
        .elements()
        .iter()
        .any(|e| e.kind == crate::track::ElementKind::Arc && e.s_start_m == p.s_start_m)
}

fn end_pose(network: &Network, i: usize, pose: Pose, forward: bool) -> Pose {
    let own = own_points(network, i);
    let map = transform(&own, pose, forward);
    let far = if forward { own[own.len() - 1] } else { own[0] };
    let anchor = if forward { own[0] } else { own[own.len() - 1] };
    let (x, y) = map((far.0, far.1));
    let turn = if forward {
        pose.heading - anchor.2
    } else {
        pose.heading - (anchor.2 + std::f64::consts::PI)
    };
    let heading = if forward {
        far.2 + turn
    } else {
        far.2 + std::f64::consts::PI + turn
    };
    Pose { x, y, heading }
}
