use gensim_mesh::Vec3;

/// A viewing direction: the camera looks along `-forward`, with y up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Rotation of the scene about the vertical axis before projecting, degrees
    /// (0 = front view of a body facing +z).
    pub yaw_deg: f64,
}

impl View {
    pub const FRONT: View = View { yaw_deg: 0.0 };
    pub const SIDE: View = View { yaw_deg: 90.0 };
    pub const BACK: View = View { yaw_deg: 180.0 };
    pub const THREE_QUARTER: View = View { yaw_deg: 35.0 };

    /// Camera coordinates of a world point: x right, y up, z towards the viewer.
    pub fn to_camera(&self, p: &Vec3) -> Vec3 {
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        Vec3::new(c * p.x - s * p.z, p.y, s * p.x + c * p.z)
    }
}
