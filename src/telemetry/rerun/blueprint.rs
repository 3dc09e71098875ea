//! The default blueprint, built from Rerun's blueprint archetypes with ids derived from fixed
//! names (the Rust blueprint API draws random ids, which would make recordings differ).

use rerun::external::re_log_types::{
    ApplicationId, BlueprintActivationCommand, LogMsg, SetStoreInfo, StoreId, StoreInfo, StoreKind,
    StoreSource,
};
use rerun::log::Chunk;
use rerun::time::{TimeInt, TimePoint, Timeline};
use rerun::{components, datatypes, AsComponents};

use super::{Ids, APP_ID};

/// The default blueprint: the 3D view (its eye tracking the trunk) above the event log,
/// beside a grid of plots, one per unit: position, orientation, linear and angular velocity
/// errors, planned normal forces, joint torques, cost, solver (and the critic for RQL).
fn blueprint_messages(panels: Panels) -> Vec<(String, Box<dyn AsComponents>)> {
    use rerun::blueprint::components as bpc;
    use rerun::external::re_sdk_types::blueprint::archetypes as bp;
    let uuid = |name: &str| {
        // A fixed, name-derived id (FNV-1a over the name), so the blueprint is the same
        // for every run.
        let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
        for b in name.bytes() {
            h ^= b as u128;
            h = h.wrapping_mul(0x0000000001000000000000000000013B);
        }
        datatypes::Uuid {
            bytes: h.to_be_bytes(),
        }
    };
    let view_path = |name: &str| format!("view/{}", uuid_string(&uuid(name)));
    let container_path = |name: &str| format!("container/{}", uuid_string(&uuid(name)));
    let mut out: Vec<(String, Box<dyn AsComponents>)> = Vec::new();
    let mut view = |name: &str, class: &str, origin: &str, contents: &[&str]| {
        let path = view_path(name);
        out.push((
            format!("{path}/ViewContents"),
            Box::new(bp::ViewContents::new(
                contents
                    .iter()
                    .map(|q| bpc::QueryExpression(q.to_string().into())),
            )),
        ));
        out.push((
            path.clone(),
            Box::new(
                bp::ViewBlueprint::new(bpc::ViewClass(class.to_string().into()))
                    .with_display_name(components::Name(name.to_string().into()))
                    .with_space_origin(origin.to_string()),
            ),
        ));
        path
    };
    let world = view("robot", "3D", "/world", &["/world/**"]);
    let tracking = |names: [&str; 3]| names.map(|n| format!("/plots/tracking/{n}"));
    let mut plot_groups: Vec<(&str, &str, Vec<String>)> = vec![
        (
            "position error (m)",
            "/plots/tracking",
            tracking(["x", "y", "z"]).to_vec(),
        ),
        (
            "orientation error (rad)",
            "/plots/tracking",
            tracking(["roll", "pitch", "yaw"]).to_vec(),
        ),
        (
            "velocity error (m/s)",
            "/plots/tracking",
            tracking(["vx", "vy", "vz"]).to_vec(),
        ),
        (
            "angular velocity error (rad/s)",
            "/plots/tracking",
            tracking(["wx", "wy", "wz"]).to_vec(),
        ),
        (
            "planned normal force (N)",
            "/plots/forces",
            vec!["$origin/**".into()],
        ),
        (
            "joint torque (N m)",
            "/plots/torques",
            vec!["$origin/**".into()],
        ),
        ("running cost", "/plots/cost", vec!["$origin/**".into()]),
        ("solver", "/plots/solver", vec!["$origin/**".into()]),
    ];
    if panels.critic {
        plot_groups.push(("critic", "/plots/critic", vec!["$origin/**".into()]));
    }
    if panels.estimator {
        plot_groups.push((
            "estimate error: velocity (m/s)",
            "/plots/estimator/velocity_error",
            vec!["$origin/**".into()],
        ));
        plot_groups.push((
            "estimate error: position (m)",
            "/plots/estimator/position_error",
            vec!["$origin/**".into()],
        ));
    }
    let plots: Vec<String> = plot_groups
        .iter()
        .map(|(name, origin, contents)| {
            let contents: Vec<&str> = contents.iter().map(String::as_str).collect();
            view(name, "TimeSeries", origin, &contents)
        })
        .collect();
    let log = view("events", "TextLog", "/log", &["/log"]);
    // The eye starts behind and to the right of the robot and follows the trunk.
    out.push((
        format!("{world}/EyeControls3D"),
        Box::new(
            bp::EyeControls3D::new()
                .with_kind(bpc::Eye3DKind::Orbital)
                .with_position([-0.9f32, -1.3, 0.75])
                .with_look_target([0.0f32, 0.0, 0.25])
                .with_eye_up([0.0f32, 0.0, 1.0])
                .with_tracking_entity("/world/robot/trunk"),
        ),
    ));
    let mut container =
        |name: &str, kind: bpc::ContainerKind, children: &[String], shares: Option<[f32; 2]>| {
            let mut c = bp::ContainerBlueprint::new(kind)
                .with_display_name(components::Name(name.to_string().into()))
                .with_contents(
                    children
                        .iter()
                        .map(|p| bpc::IncludedContent(p.clone().into())),
                );
            if let Some(s) = shares {
                c = match kind {
                    bpc::ContainerKind::Horizontal => {
                        c.with_col_shares(s.map(|v| bpc::ColumnShare(datatypes::Float32(v))))
                    }
                    _ => c.with_row_shares(s.map(|v| bpc::RowShare(datatypes::Float32(v)))),
                };
            }
            out.push((container_path(name), Box::new(c)));
            container_path(name)
        };
    let tabs = container("plots", bpc::ContainerKind::Grid, &plots, None);
    let left = container(
        "left",
        bpc::ContainerKind::Vertical,
        &[world, log],
        Some([3.0, 1.0]),
    );
    container(
        "root",
        bpc::ContainerKind::Horizontal,
        &[left, tabs],
        Some([1.0, 1.0]),
    );
    out.push((
        "viewport".into(),
        Box::new(
            bp::ViewportBlueprint::new()
                .with_root_container(bpc::RootContainer(uuid("root")))
                .with_auto_layout(bpc::AutoLayout(datatypes::Bool(false)))
                .with_auto_views(bpc::AutoViews(datatypes::Bool(false))),
        ),
    ));
    out
}

/// The optional plot panels.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Panels {
    /// The RQL critic's weights and residual.
    pub(super) critic: bool,
    /// The state estimate's errors.
    pub(super) estimator: bool,
}

/// The blueprint store's messages: store info, blueprint chunks, and the command that makes
/// it the active (and default) blueprint the moment a viewer reads it.
pub(super) fn blueprint_log_msgs(
    panels: Panels,
) -> Result<(Vec<LogMsg>, BlueprintActivationCommand), String> {
    let blueprint = StoreId::new(
        StoreKind::Blueprint,
        ApplicationId::from(APP_ID),
        "quadlab-default-blueprint",
    );
    let mut ids = Ids(1 << 40);
    let info = StoreInfo::new(blueprint.clone(), StoreSource::Other(APP_ID.into()));
    let mut msgs = vec![LogMsg::SetStoreInfo(SetStoreInfo {
        row_id: ids.row().as_tuid(),
        info,
    })];
    let time = TimePoint::default().with(
        Timeline::new_sequence("blueprint"),
        TimeInt::new_temporal(0),
    );
    for (path, arch) in blueprint_messages(panels) {
        let chunk = Chunk::builder_with_id(ids.chunk(), path.as_str())
            .with_archetype(ids.row(), time.clone(), arch.as_ref())
            .build()
            .map_err(|e| e.to_string())?;
        msgs.push(LogMsg::ArrowMsg(
            blueprint.clone(),
            chunk.to_arrow_msg().map_err(|e| e.to_string())?,
        ));
    }
    Ok((msgs, BlueprintActivationCommand::make_active(blueprint)))
}

fn uuid_string(u: &datatypes::Uuid) -> String {
    let b = u.bytes;
    format!(
        "{:02x}{:02x}{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}{:02x}{:02x}{:02x}{:02x}",
        b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]
    )
}
