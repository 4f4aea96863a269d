//! A small native co-simulation master on the `fmi` crate's *import* API (its own unzip, XML
//! parser and library loader — nothing of this crate's FMI layer): used by the native-master
//! binary, the valgrind test and the benchmarks.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, Instance};
use fmi::fmi2::schema::Causality;
use fmi::traits::FmiImport;
use fmi::CS;
use std::collections::HashMap;

/// One imported FMU instance with name-based access to its real variables.
pub struct Unit {
    pub inst: Instance<CS>,
    pub vr: HashMap<String, u32>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
    pub parameters: Vec<String>,
    pub calculated: Vec<String>,
    pub model_name: String,
    #[allow(dead_code)]
    import: Box<Fmi2Import>,
}

impl Unit {
    /// Load and instantiate an `.fmu` (real variables only are mapped).
    pub fn load(path: &str, name: &str) -> Result<Unit, String> {
        let import: Box<Fmi2Import> = Box::new(fmi::import::from_path(path).map_err(|e| format!("{}: {}", path, e))?);
        let md = import.model_description();
        let model_name = md.model_name.clone();
        let (mut vr, mut inputs, mut outputs, mut parameters, mut calculated) = (HashMap::new(), vec![], vec![], vec![], vec![]);
        for v in &md.model_variables.variables {
            let real = matches!(v.elem, fmi::fmi2::schema::ScalarVariableElement::Real(_));
            if !real {
                continue;
            }
            vr.insert(v.name.clone(), v.value_reference);
            match v.causality {
                Causality::Input => inputs.push(v.name.clone()),
                Causality::Output => outputs.push(v.name.clone()),
                Causality::Parameter => parameters.push(v.name.clone()),
                Causality::CalculatedParameter => calculated.push(v.name.clone()),
                _ => {}
            }
        }
        let inst = import.instantiate_cs(name, false, false).map_err(|e| format!("{}: {}", path, e))?;
        Ok(Unit { inst, vr, inputs, outputs, parameters, calculated, model_name, import })
    }

    pub fn get(&mut self, names: &[String]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr[n]).collect();
        let mut v = vec![0.0; vrs.len()];
        self.inst.get_real(&vrs, &mut v).expect("fmi2GetReal");
        v
    }

    pub fn set(&mut self, names: &[String], v: &[f64]) {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr[n]).collect();
        self.inst.set_real(&vrs, v).expect("fmi2SetReal");
    }
}

/// A mechanics/drive pair wired by port name (output of one = input of the other).
pub struct Pair {
    pub mech: Unit,
    pub drive: Unit,
    pub m2d: Vec<String>,
    pub d2m: Vec<String>,
}

impl Pair {
    pub fn load(mech: &str, drive: &str) -> Result<Pair, String> {
        let mech = Unit::load(mech, "mechanics")?;
        let drive = Unit::load(drive, "drive")?;
        let m2d = mech.outputs.iter().filter(|n| drive.inputs.contains(n)).cloned().collect();
        let d2m = drive.outputs.iter().filter(|n| mech.inputs.contains(n)).cloned().collect();
        Ok(Pair { mech, drive, m2d, d2m })
    }

    /// setupExperiment, initialisation with exchange (and calculated parameters of one FMU
    /// copied to the parameter of the same name of the other).
    pub fn initialize(&mut self) {
        for u in [&mut self.mech, &mut self.drive] {
            u.inst.setup_experiment(None, 0.0, None).expect("setupExperiment");
            u.inst.enter_initialization_mode().expect("enterInitializationMode");
        }
        let shared: Vec<String> = self.mech.calculated.iter().filter(|n| self.drive.parameters.contains(n)).cloned().collect();
        if !shared.is_empty() {
            let x = self.mech.get(&shared);
            self.drive.set(&shared, &x);
        }
        for _ in 0..3 {
            let f = self.drive.get(&self.d2m);
            self.mech.set(&self.d2m, &f);
            let x = self.mech.get(&self.m2d);
            self.drive.set(&self.m2d, &x);
        }
        self.mech.inst.exit_initialization_mode().expect("exitInitializationMode");
        self.drive.inst.exit_initialization_mode().expect("exitInitializationMode");
    }

    /// One communication step, Gauss-Seidel (mechanics first) or Jacobi.
    pub fn step(&mut self, t: f64, h: f64, jacobi: bool) -> Result<(), String> {
        if jacobi {
            let f = self.drive.get(&self.d2m);
            let x = self.mech.get(&self.m2d);
            self.mech.set(&self.d2m, &f);
            self.drive.set(&self.m2d, &x);
            self.mech.inst.do_step(t, h, true).map_err(|e| format!("mechanics: {:?}", e))?;
            self.drive.inst.do_step(t, h, true).map_err(|e| format!("drive: {:?}", e))?;
        } else {
            let f = self.drive.get(&self.d2m);
            self.mech.set(&self.d2m, &f);
            self.mech.inst.do_step(t, h, true).map_err(|e| format!("mechanics: {:?}", e))?;
            let x = self.mech.get(&self.m2d);
            self.drive.set(&self.m2d, &x);
            self.drive.inst.do_step(t, h, true).map_err(|e| format!("drive: {:?}", e))?;
        }
        Ok(())
    }
}
