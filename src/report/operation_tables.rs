//! Tables of an operation sample and of a virtual track, built from the library's records
//! (units in the column names), ready for [`super::tables::write_table_set`].

use super::tables::{ColumnData, Table, TextFile};
use crate::fleet::VehicleSide;
use crate::network::{Network, RailSide, VirtualTrack};
use crate::operation::{curve_class_label, OperationModel, CURVE_CLASSES};
use crate::scenario::{OperationSample, Scenario};

/// Every table of an operation sample: `route_visits`, `section_runs`, `rail_passages`,
/// `rail_mix`, `wheel_section_km`, `wheel_curve_km`.
pub fn operation_tables(scenario: &Scenario, sample: &OperationSample) -> Vec<Table> {
    let mut tables = Vec::new();
    if let Some(model) = &scenario.operation {
        tables.push(route_visits(scenario, model, sample));
        tables.push(section_runs(scenario, sample));
    }
    tables.push(rail_passages(scenario, sample));
    tables.push(rail_mix(scenario, sample));
    tables.push(wheel_section_km(scenario, sample));
    tables.push(wheel_curve_km(scenario, sample));
    tables
}

fn route_visits(scenario: &Scenario, model: &OperationModel, sample: &OperationSample) -> Table {
    let (mut vehicle, mut route, mut kind, mut start, mut sojourn, mut payload) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for h in &sample.histories {
        let id = &scenario.fleet.vehicles[h.vehicle].id;
        for v in &h.visits {
            vehicle.push(id.clone());
            route.push(model.routes[v.route as usize].id.clone());
            kind.push(v.kind.name().to_string());
            start.push(v.start_s);
            sojourn.push(v.sojourn_s);
            payload.push(f64::from(v.payload_kg));
        }
    }
    Table::new("route_visits")
        .with("vehicle", ColumnData::Str(vehicle))
        .with("route", ColumnData::Str(route))
        .with("kind", ColumnData::Str(kind))
        .with("start_s", ColumnData::F64(start))
        .with("sojourn_s", ColumnData::F64(sojourn))
        .with("payload_kg", ColumnData::F64(payload))
}

fn section_runs(scenario: &Scenario, sample: &OperationSample) -> Table {
    let net = &scenario.network;
    let rows: usize = sample.histories.iter().map(|h| h.runs.len()).sum();
    let mut vehicle = Vec::with_capacity(rows);
    let mut section = Vec::with_capacity(rows);
    let mut direction = Vec::with_capacity(rows);
    let mut track = Vec::with_capacity(rows);
    let mut leading = Vec::with_capacity(rows);
    let mut start = Vec::with_capacity(rows);
    let mut payload = Vec::with_capacity(rows);
    for h in &sample.histories {
        let id = &scenario.fleet.vehicles[h.vehicle].id;
        for r in &h.runs {
            let s = net.section(r.section as usize);
            vehicle.push(id.clone());
            section.push(s.id.clone());
            direction.push(r.direction.name().to_string());
            track.push(s.track_use(r.direction).name().to_string());
            leading.push(u32::from(r.leading_end.number()));
            start.push(r.start_s);
            payload.push(f64::from(r.payload_kg));
        }
    }
    Table::new("section_runs")
        .with("vehicle", ColumnData::Str(vehicle))
        .with("section", ColumnData::Str(section))
        .with("direction", ColumnData::Str(direction))
        .with("track", ColumnData::Str(track))
        .with("leading_end", ColumnData::U32(leading))
        .with("start_s", ColumnData::F64(start))
        .with("payload_kg", ColumnData::F64(payload))
}

/// (section id, track name, rail name) of every rail with traffic, in network order.
fn used_rails(net: &Network) -> Vec<(usize, crate::network::TrackUse, RailSide)> {
    let mut out = Vec::new();
    for (i, s) in net.sections().iter().enumerate() {
        for &t in s.tracks() {
            for rail in RailSide::BOTH {
                out.push((i, t, rail));
            }
        }
    }
    out
}

fn rail_passages(scenario: &Scenario, sample: &OperationSample) -> Table {
    let net = &scenario.network;
    let (mut section, mut track, mut rail, mut passes, mut axles, mut mgt, mut outer) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (i, t, r) in used_rails(net) {
        let traffic = sample.account.rail(i, t, r);
        let s = net.section(i);
        section.push(s.id.clone());
        track.push(t.name().to_string());
        rail.push(r.name().to_string());
        passes.push(traffic.vehicle_passes);
        axles.push(traffic.axle_passages);
        mgt.push(traffic.gross_tonnes / 1e6);
        outer.push(rail_role(s, r).to_string());
    }
    Table::new("rail_passages")
        .with("section", ColumnData::Str(section))
        .with("track", ColumnData::Str(track))
        .with("rail", ColumnData::Str(rail))
        .with("rail_role", ColumnData::Str(outer))
        .with("vehicle_passes", ColumnData::F64(passes))
        .with("axle_passages", ColumnData::F64(axles))
        .with("gross_mgt", ColumnData::F64(mgt))
}

/// "outer"/"inner" for a rail of a section whose curvature is mostly one way; else "mixed"
/// or "straight".
fn rail_role(s: &crate::network::TrackSection, rail: RailSide) -> &'static str {
    let (left, right) = s.pieces().iter().fold((0.0, 0.0), |(l, r), p| {
        if p.curvature_per_m > 0.0 {
            (l + p.length_m * p.curvature_per_m, r)
        } else {
            (l, r - p.length_m * p.curvature_per_m)
        }
    });
    if left == 0.0 && right == 0.0 {
        return "straight";
    }
    let left_dominates = left >= 0.9 * (left + right);
    let right_dominates = right >= 0.9 * (left + right);
    match (rail, left_dominates, right_dominates) {
        (RailSide::Right, true, _) | (RailSide::Left, _, true) => "outer",
        (RailSide::Left, true, _) | (RailSide::Right, _, true) => "inner",
        _ => "mixed",
    }
}

fn rail_mix(scenario: &Scenario, sample: &OperationSample) -> Table {
    let net = &scenario.network;
    let fleet = &scenario.fleet;
    let (mut section, mut track, mut rail, mut what, mut id, mut count) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (i, t, r) in used_rails(net) {
        let traffic = sample.account.rail(i, t, r);
        let mut push = |kind: &str, name: String, value: f64| {
            if value > 0.0 {
                section.push(net.section(i).id.clone());
                track.push(t.name().to_string());
                rail.push(r.name().to_string());
                what.push(kind.to_string());
                id.push(name);
                count.push(value);
            }
        };
        for (k, v) in traffic.axles_by_type.iter().enumerate() {
            push("vehicle_type_axles", fleet.vehicle_types[k].id.clone(), *v);
        }
        for (k, v) in traffic.wheels_by_class.iter().enumerate() {
            let name = fleet
                .wheel_classes
                .get(k)
                .map_or_else(|| "individual".to_string(), |c| c.id.clone());
            push("wheel_class_wheels", name, *v);
        }
    }
    Table::new("rail_mix")
        .with("section", ColumnData::Str(section))
        .with("track", ColumnData::Str(track))
        .with("rail", ColumnData::Str(rail))
        .with("kind", ColumnData::Str(what))
        .with("id", ColumnData::Str(id))
        .with("passages", ColumnData::F64(count))
}

fn wheels(scenario: &Scenario) -> Vec<(usize, u32, VehicleSide)> {
    let mut out = Vec::new();
    for (v, vehicle) in scenario.fleet.vehicles.iter().enumerate() {
        for w in &vehicle.wheels {
            out.push((v, w.axle, w.side));
        }
    }
    out
}

fn wheel_section_km(scenario: &Scenario, sample: &OperationSample) -> Table {
    let net = &scenario.network;
    let (
        mut vehicle,
        mut axle,
        mut side,
        mut section,
        mut track,
        mut rail,
        mut position,
        mut runs,
        mut km,
    ) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (v, a, s) in wheels(scenario) {
        for row in sample
            .account
            .wheel_section_km(net, &scenario.fleet, v, a, s)
        {
            vehicle.push(scenario.fleet.vehicles[v].id.clone());
            axle.push(a);
            side.push(s.name().to_string());
            section.push(net.section(row.section).id.clone());
            track.push(row.track.name().to_string());
            rail.push(row.rail.name().to_string());
            position.push(row.position_from_front);
            runs.push(row.traversals);
            km.push(row.km);
        }
    }
    Table::new("wheel_section_km")
        .with("vehicle", ColumnData::Str(vehicle))
        .with("axle", ColumnData::U32(axle))
        .with("side", ColumnData::Str(side))
        .with("section", ColumnData::Str(section))
        .with("track", ColumnData::Str(track))
        .with("rail", ColumnData::Str(rail))
        .with("position_from_front", ColumnData::U32(position))
        .with("traversals", ColumnData::U64(runs))
        .with("km", ColumnData::F64(km))
}

fn wheel_curve_km(scenario: &Scenario, sample: &OperationSample) -> Table {
    let (mut vehicle, mut axle, mut side, mut class, mut outer, mut inner) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    for (v, a, s) in wheels(scenario) {
        let km = sample.account.wheel_curve_km(v, s);
        for (c, row) in km.iter().enumerate().take(CURVE_CLASSES) {
            vehicle.push(scenario.fleet.vehicles[v].id.clone());
            axle.push(a);
            side.push(s.name().to_string());
            class.push(curve_class_label(c));
            outer.push(row[0]);
            inner.push(row[1]);
        }
    }
    Table::new("wheel_curve_km")
        .with("vehicle", ColumnData::Str(vehicle))
        .with("axle", ColumnData::U32(axle))
        .with("side", ColumnData::Str(side))
        .with("curve_class", ColumnData::Str(class))
        .with("km_outer_rail", ColumnData::F64(outer))
        .with("km_inner_rail", ColumnData::F64(inner))
}

fn cant_text(range_m: (f64, f64)) -> String {
    let (lo, hi) = (range_m.0 * 1e3, range_m.1 * 1e3);
    if hi == 0.0 {
        "0".into()
    } else if hi.is_finite() {
        format!(">{lo:.0}–{hi:.0}")
    } else {
        format!(">{lo:.0}")
    }
}

/// The virtual-track table (seed 002 Table 1 columns) and its Markdown with the error
/// statistics.
pub fn virtual_track_outputs(title: &str, vt: &VirtualTrack) -> (Table, TextFile) {
    let classes = &vt.classes;
    let radius = |c: &crate::network::VirtualTrackClass| {
        if c.straight {
            ("∞".to_string(), "∞".to_string(), "∞".to_string())
        } else {
            let lo = if c.radius_min_m > 0.0 {
                format!("{:.0}", c.radius_min_m)
            } else {
                "0".into()
            };
            (
                lo,
                format!("{:.0}", c.radius_max_m),
                format!("{:.0}", c.mean_radius_m),
            )
        }
    };
    let table = Table::new("virtual_track")
        .with(
            "radius_min_m",
            ColumnData::F64(classes.iter().map(|c| c.radius_min_m).collect()),
        )
        .with(
            "radius_max_m",
            ColumnData::F64(classes.iter().map(|c| c.radius_max_m).collect()),
        )
        .with(
            "mean_radius_m",
            ColumnData::F64(classes.iter().map(|c| c.mean_radius_m).collect()),
        )
        .with(
            "cant_range_mm",
            ColumnData::Str(classes.iter().map(|c| cant_text(c.cant_range_m)).collect()),
        )
        .with(
            "cant_mm",
            ColumnData::F64(classes.iter().map(|c| c.cant_m * 1e3).collect()),
        )
        .with(
            "speed_kmh",
            ColumnData::F64(classes.iter().map(|c| c.speed_mps * 3.6).collect()),
        )
        .with(
            "weight_percent",
            ColumnData::F64(classes.iter().map(|c| c.weight * 100.0).collect()),
        )
        .with(
            "vehicle_km",
            ColumnData::F64(classes.iter().map(|c| c.vehicle_km).collect()),
        );
    let mut md = format!("# Virtual track: {title}\n\n");
    md.push_str("Classes in the form of seed 002 Table 1 (weights: share of vehicle-km).\n\n");
    md.push_str("| R min (m) | R max (m) | R m (m) | Δh (mm) | h (mm) | V (km/h) | p_k (%) |\n");
    md.push_str("|---:|---:|---:|---:|---:|---:|---:|\n");
    for c in classes {
        let (lo, hi, rm) = radius(c);
        md.push_str(&format!(
            "| {lo} | {hi} | {rm} | {} | {:.0} | {:.0} | {:.3} |\n",
            cant_text(c.cant_range_m),
            c.cant_m * 1e3,
            c.speed_mps * 3.6,
            c.weight * 100.0
        ));
    }
    md.push_str("\n## Error of the virtual track against the full network\n\n");
    md.push_str("Preserved by construction: class weights, mean curvature, mean cant deficiency. ");
    md.push_str("Not preserved: the spread within classes (RMS values, distributions).\n\n");
    md.push_str("| statistic | network | virtual track | error |\n|---|---:|---:|---:|\n");
    for s in &vt.comparisons {
        md.push_str(&format!(
            "| {} ({}) | {:.4} | {:.4} | {:+.4} |\n",
            s.name,
            s.unit,
            s.network,
            s.virtual_track,
            s.error()
        ));
    }
    md.push_str(&format!(
        "| KS distance, curvature distribution | | | {:.4} |\n| KS distance, cant-deficiency \
            distribution | | | {:.4} |\n",
        vt.ks_curvature, vt.ks_cant_deficiency
    ));
    (
        table,
        TextFile {
            name: "virtual_track.md".into(),
            text: md,
        },
    )
}
