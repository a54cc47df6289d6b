//! `mantra inspect`: joints, link poses, centre of mass and Jacobians of a robot description
//! at a configuration (a named posture, a q file, or the neutral configuration).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use crate::kinematics::{
    BaseKind, Configuration, Data, JointKind, Model, Postures, center_of_mass, com_jacobian,
    forward_kinematics, link_pose, point_jacobian, read_configuration,
};
use anyhow::Context;
use nalgebra::{Matrix3xX, Matrix6xX, Vector3};
use serde::Serialize;
use serde::ser::SerializeMap;

/// Arguments of `mantra inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The robot description (URDF).
    pub urdf: PathBuf,
    /// A named posture of the postures file (default file: `postures.yaml` beside the URDF).
    #[arg(long, conflicts_with = "q")]
    pub posture: Option<String>,
    /// A configuration file: joint names -> positions (unnamed joints are 0), optional
    /// `base: {position: [x, y, z], quaternion: [w, x, y, z]}`.
    #[arg(long, value_name = "FILE.yaml")]
    pub q: Option<PathBuf>,
    /// The postures file to read `--posture` from.
    #[arg(long, value_name = "FILE", requires = "posture")]
    pub postures: Option<PathBuf>,
    /// Give the model a floating base: Jacobians get the 6 base columns first (6 + n).
    #[arg(long)]
    pub floating: bool,
    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    pub json: bool,
}

/// A map serialized in the order of its entries.
struct Ordered<T>(Vec<(String, T)>);

impl<T: Serialize> Serialize for Ordered<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(Serialize)]
struct LinkOut {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

#[derive(Serialize)]
struct BaseOut {
    position: [f64; 3],
    quaternion: [f64; 4],
}

#[derive(Serialize)]
struct Report {
    robot: String,
    floating_base: bool,
    joint_order: Vec<String>,
    q: Vec<f64>,
    base: BaseOut,
    links: Ordered<LinkOut>,
    com: [f64; 3],
    mass: f64,
    jacobians: Ordered<Vec<Vec<f64>>>,
    com_jacobian: Vec<Vec<f64>>,
}

fn vec3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Runs `mantra inspect`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let base = if args.floating {
        BaseKind::Floating
    } else {
        BaseKind::Fixed
    };
    let model = Model::from_urdf_file(&args.urdf, base).context("cannot load the robot")?;
    let (q, source) = configuration(&model, &args)?;
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &q).context("cannot evaluate the configuration")?;
    let out = if args.json {
        let mut text = serde_json::to_string_pretty(&report(&model, &data, &q))?;
        text.push('\n');
        text
    } else {
        summary(&model, &data, &q, &source)
    };
    print!("{out}");
    Ok(ExitCode::SUCCESS)
}

fn configuration(model: &Model, args: &Args) -> anyhow::Result<(Configuration, String)> {
    if let Some(name) = &args.posture {
        let file = match &args.postures {
            Some(f) => f.clone(),
            None => Postures::file_beside(&args.urdf),
        };
        let postures = Postures::read(&file).context("cannot read the postures")?;
        let q = postures
            .configuration(model, name)
            .context("cannot use the posture")?;
        return Ok((q, format!("posture `{name}` of {}", file.display())));
    }
    if let Some(file) = &args.q {
        let q = read_configuration(model, file).context("cannot read the configuration")?;
        return Ok((q, format!("configuration file {}", file.display())));
    }
    Ok((
        Configuration::neutral(model),
        "neutral (every joint at 0, base at the origin)".to_string(),
    ))
}

fn rows<const R: usize>(
    m: &nalgebra::OMatrix<f64, nalgebra::Const<R>, nalgebra::Dyn>,
) -> Vec<Vec<f64>> {
    (0..R).map(|r| m.row(r).iter().copied().collect()).collect()
}

fn report(model: &Model, data: &Data, q: &Configuration) -> Report {
    let mut links = Vec::new();
    let mut jacobians = Vec::new();
    let mut j = Matrix6xX::zeros(model.nv());
    for id in model.link_ids() {
        let link = model.link(id);
        let pose = link_pose(data, id);
        let r = pose.rotation.to_rotation_matrix();
        let m = r.matrix();
        links.push((
            link.name.clone(),
            LinkOut {
                position: vec3(&pose.translation.vector),
                rotation: [
                    [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                    [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                    [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
                ],
            },
        ));
        point_jacobian(model, data, id, &Vector3::zeros(), &mut j);
        jacobians.push((link.name.clone(), rows(&j)));
    }
    let mut jc = Matrix3xX::zeros(model.nv());
    com_jacobian(model, data, &mut jc);
    let quat = q.base_orientation.quaternion();
    Report {
        robot: model.name().to_string(),
        floating_base: model.base() == BaseKind::Floating,
        joint_order: model.joint_names().iter().map(|s| s.to_string()).collect(),
        q: q.joints.iter().copied().collect(),
        base: BaseOut {
            position: vec3(&q.base_position),
            quaternion: [quat.w, quat.i, quat.j, quat.k],
        },
        links: Ordered(links),
        com: vec3(&center_of_mass(data)),
        mass: model.total_mass(),
        jacobians: Ordered(jacobians),
        com_jacobian: rows(&jc),
    }
}

fn limit(v: f64) -> String {
    if v.is_finite() {
        format!("{v:8.4}")
    } else {
        format!("{:>8}", if v > 0.0 { "+inf" } else { "-inf" })
    }
}

fn summary(model: &Model, data: &Data, q: &Configuration, source: &str) -> String {
    let mut s = String::new();
    let base = match model.base() {
        BaseKind::Fixed => "fixed base".to_string(),
        BaseKind::Floating => format!(
            "floating base, {} = 6 + {} velocity coordinates",
            model.nv(),
            model.n_joints()
        ),
    };
    let _ = writeln!(
        s,
        "robot `{}` ({}): {} links, {} actuated joints, root `{}`, {}",
        model.name(),
        model.file().display(),
        model.links().len(),
        model.n_joints(),
        model.root_link(),
        base
    );
    let _ = writeln!(s, "total mass: {:.4} kg", model.total_mass());
    let c = center_of_mass(data);
    let _ = writeln!(s, "configuration: {source}");
    let _ = writeln!(s, "centre of mass: [{:.4}, {:.4}, {:.4}] m", c.x, c.y, c.z);
    let _ = writeln!(
        s,
        "\njoints in coordinate order (column = Jacobian column):"
    );
    let _ = writeln!(
        s,
        "  {:>3} {:>6}  {:<16} {:<10} {:>8} {:>8} {:>8}  {:<12} -> child",
        "#", "column", "name", "type", "lower", "upper", "q", "parent"
    );
    for (i, joint) in model.joints().iter().enumerate() {
        let kind = match joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(
            s,
            "  {:>3} {:>6}  {:<16} {:<10} {} {} {:8.4}  {:<12} -> {}",
            i,
            model.joint_column(i),
            joint.name,
            kind,
            limit(joint.lower),
            limit(joint.upper),
            q.joints[i],
            joint.parent_link,
            joint.child_link
        );
    }
    let _ = writeln!(
        s,
        "\nnamed links (leaves of the tree) and their chains from the root:"
    );
    for id in model.leaf_links() {
        let p = link_pose(data, id).translation.vector;
        let joints = model.chain_joint_names(id);
        let _ = writeln!(
            s,
            "  {:<26} at [{:8.4}, {:8.4}, {:8.4}]  {} joints: {}",
            model.link(id).name,
            p.x,
            p.y,
            p.z,
            joints.len(),
            if joints.is_empty() {
                "-".to_string()
            } else {
                joints.join(" ")
            }
        );
    }
    s
}
