//! Print the paper turbine's steady operating points (12 and 11 m/s at 11 rpm) and its blade.
use windtrain_aero::{OperatingPoint, Turbine, steady_point};

fn main() -> Result<(), windtrain_aero::AeroError> {
    let t = Turbine::paper()?;
    for i in 0..t.blade.len() {
        println!(
            "r {:6.2} m  chord {:5.2} m  twist {:5.1} deg  polar {}",
            t.blade.r_m[i],
            t.blade.chord_m[i],
            t.blade.twist_rad[i].to_degrees(),
            t.blade.polar(i).name
        );
    }
    for v in [8.0, 10.0, 11.0, 12.0, 14.0, 16.0] {
        let op = OperatingPoint {
            wind_speed_m_s: v,
            rotor_speed_rpm: 11.0,
            pitch_rad: 0.0,
        };
        let s = steady_point(&t, &op)?;
        println!(
            "V {v:4.1}: P {:.3} MW Q {:.3} MN m T {:.0} kN Cp {:.3} Ct {:.3} {:?}",
            s.power_w / 1e6,
            s.torque_n_m / 1e6,
            s.thrust_n / 1e3,
            s.cp,
            s.ct,
            s.status
        );
    }
    Ok(())
}
