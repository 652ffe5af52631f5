//! Files: VTK for ParaView (`vtk.rs`) and checkpoints that resume a run
//! bit for bit (`checkpoint.rs`).

mod checkpoint;
pub mod vtk;
