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

/// The default blueprint: the 3D view beside tabs of plots grouped by kind, and the
/// event log.
fn blueprint_messages(critic: bool) -> Vec<(String, Box<dyn AsComponents>)> {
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
    let mut plot_groups = vec![
        ("tracking errors", "/plots/tracking"),
        ("running cost", "/plots/cost"),
        ("solver", "/plots/solver"),
        ("joint torques", "/plots/torques"),
    ];
    if critic {
        plot_groups.push(("critic", "/plots/critic"));
    }
    let plots: Vec<String> = plot_groups
        .iter()
        .map(|(name, origin)| view(name, "TimeSeries", origin, &["$origin/**"]))
        .collect();
    let log = view("events", "TextLog", "/log", &["/log"]);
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
    let tabs = container("plots", bpc::ContainerKind::Tabs, &plots, None);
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

/// The blueprint store's messages: store info, blueprint chunks, activation.
pub(super) fn blueprint_log_msgs(
    critic: bool,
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
    for (path, arch) in blueprint_messages(critic) {
        let chunk = Chunk::builder_with_id(ids.chunk(), path.as_str())
            .with_archetype(ids.row(), time.clone(), arch.as_ref())
            .build()
            .map_err(|e| e.to_string())?;
        msgs.push(LogMsg::ArrowMsg(
            blueprint.clone(),
            chunk.to_arrow_msg().map_err(|e| e.to_string())?,
        ));
    }
    Ok((msgs, BlueprintActivationCommand::make_default(blueprint)))
}

fn uuid_string(u: &datatypes::Uuid) -> String {
    let b = u.bytes;
    format!(
        "{:02x}{:02x}{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}-{:02x}{:02x}{:02x}{:02x}{:02x}{:02x}",
        b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12], b[13], b[14], b[15]
    )
}
