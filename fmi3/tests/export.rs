//! A model written once on the `fmi2` layer (a table, `fmi2::table_accessors!`) and exported
//! through both ABIs in a crate that denies `unsafe`, called through its FMI 3.0 `extern "C"`
//! functions: the UInt32 row, `time`, a panic becoming fmi3Fatal (only fmi3FreeInstance
//! afterwards), and the same model's FMI 2.0 exports next to them.
#![deny(unsafe_code)]

use fmi2::description::{Capabilities, Causality, Initial, ModelInfo, Variability};
use fmi2::variables::{Access, Changed, Table, Variable, Variables};
use fmi2::{CallResult, Context, StateReader, StateWriter};
use std::sync::LazyLock;

#[derive(Clone, Default)]
struct Values {
    gain: f64,
}

#[derive(Default)]
struct Counter {
    values: Values,
    out: f64,
    count: i32,
}

static TABLE: LazyLock<Table<Values, Counter>> = LazyLock::new(|| {
    Table::new(
        vec![
            Variable::new(
                "gain",
                Causality::Parameter,
                Variability::Fixed,
                None,
                Access::Real {
                    get: |v: &Values| v.gain,
                    set: |v: &mut Values, x| {
                        v.gain = x;
                        Ok(())
                    },
                },
            ),
            Variable::new(
                "out",
                Causality::Output,
                Variability::Discrete,
                Some(Initial::Calculated),
                Access::RealOutput(|c: &Counter| c.out),
            ),
            Variable::new(
                "count",
                Causality::Output,
                Variability::Discrete,
                Some(Initial::Calculated),
                Access::IntegerOutput(|c: &Counter| c.count),
            )
            .unsigned(),
        ],
        &Values { gain: 2.0 },
        &[],
    )
});

fn info() -> ModelInfo {
    ModelInfo {
        model_identifier: "Counter",
        description: "counts down from 0, wrapping".into(),
        version: "1",
        generation_tool: "test",
        capabilities: Capabilities::default(),
        units: vec![],
        log_categories: fmi2::logger::all_categories(&[]),
        default_experiment: None,
    }
}

static FMI2: LazyLock<fmi2::description::Description> =
    LazyLock::new(|| fmi2::description::Description::new(&info(), &TABLE.scalar_variables()));
static FMI3: LazyLock<fmi3::description::Description> =
    LazyLock::new(|| fmi3::description::Description::new(&info(), &TABLE.scalar_variables()));

impl Variables for Counter {
    type Values = Values;
    type Outputs = Counter;
    fn table() -> &'static Table<Values, Counter> {
        &TABLE
    }
    fn values(&self) -> &Values {
        &self.values
    }
    fn outputs(&mut self, _: &Context) -> CallResult<&Counter> {
        Ok(self)
    }
    fn commit(&mut self, _: &mut Context, values: Values, _: Changed) -> CallResult {
        self.values = values;
        Ok(())
    }
}

impl fmi2::Model for Counter {
    const MODEL_IDENTIFIER: &'static str = "Counter";
    const STATE_MAGIC: [u8; 8] = *b"COUNTER1";
    type Snapshot = (f64, f64, i32);
    fn guid() -> &'static str {
        &FMI2.guid
    }
    fn instantiate(_: &mut Context) -> CallResult<Self> {
        Ok(Counter {
            values: Values { gain: 2.0 },
            ..Counter::default()
        })
    }
    fn reset(&mut self, _: &mut Context) -> CallResult {
        *self = Counter {
            values: Values { gain: 2.0 },
            ..Counter::default()
        };
        Ok(())
    }
    fmi2::table_accessors!();
    fn do_step(&mut self, _: &mut Context, current: f64, h: f64) -> CallResult {
        assert!(self.values.gain != 13.0, "unlucky gain");
        self.out = self.values.gain * (current + h);
        self.count = self.count.wrapping_sub(1);
        Ok(())
    }
    fn snapshot(&self) -> Self::Snapshot {
        (self.values.gain, self.out, self.count)
    }
    fn restore(&mut self, s: Self::Snapshot) {
        (self.values.gain, self.out, self.count) = s;
    }
    fn encode_state(s: &Self::Snapshot, w: &mut StateWriter) {
        w.f64(s.0);
        w.f64(s.1);
        w.i32(s.2);
    }
    fn decode_state(&self, _: &mut Context, r: &mut StateReader) -> Result<Self::Snapshot, String> {
        Ok((r.f64("gain")?, r.f64("out")?, r.i32("count")?))
    }
}

impl fmi3::Model for Counter {
    fn instantiation_token() -> &'static str {
        &FMI3.instantiation_token
    }
}

mod exports {
    fmi2::export_fmi2!(super::Counter);
    fmi3::export_fmi3!(super::Counter);
}

#[allow(unsafe_code)]
mod calls {
    use super::exports::*;
    use fmi3::ffi::{Instance, FMI3_ERROR, FMI3_FATAL, FMI3_OK};
    use std::ffi::CString;

    fn new(token: &str) -> Instance {
        let token = CString::new(token).unwrap();
        // SAFETY: valid strings, no callbacks.
        unsafe {
            fmi3InstantiateCoSimulation(
                c"c".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        }
    }

    fn step(c: Instance, t: f64, h: f64) -> i32 {
        let (mut e, mut term, mut r, mut l) = (false, false, false, 0.0);
        // SAFETY: a live instance, valid out-pointers.
        unsafe { fmi3DoStep(c, t, h, true, &mut e, &mut term, &mut r, &mut l) }
    }

    #[test]
    fn a_model_of_the_fmi2_layer_through_fmi3() {
        assert!(
            new(&super::FMI2.guid).is_null(),
            "the FMI 2.0 GUID is refused"
        );
        let c = new(&super::FMI3.instantiation_token);
        assert!(!c.is_null());
        // SAFETY: a live instance; arrays hold the counts given.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                FMI3_OK
            );
            assert_eq!(fmi3ExitInitializationMode(c), FMI3_OK);
            assert_eq!(step(c, 0.0, 0.5), FMI3_OK);
            let (out, count, time) = (1u32, 2u32, 3u32);
            let mut v = [0.0; 2];
            assert_eq!(
                fmi3GetFloat64(c, [out, time].as_ptr(), 2, v.as_mut_ptr(), 2),
                FMI3_OK
            );
            assert_eq!(v, [1.0, 0.5]);
            let mut n = 0u32;
            assert_eq!(fmi3GetUInt32(c, &count, 1, &mut n, 1), FMI3_OK);
            assert_eq!(n, u32::MAX, "the i32 -1 is the UInt32 2^32 - 1");
            let mut i = 0i32;
            assert_eq!(fmi3GetInt32(c, &count, 1, &mut i, 1), FMI3_ERROR);
            fmi3FreeInstance(c);
        }
        assert!(super::FMI3.xml.contains("<UInt32 name=\"count\""));
    }

    #[test]
    fn a_panic_is_fmi3_fatal_and_only_free_instance_follows() {
        let c = new(&super::FMI3.instantiation_token);
        let gain = 0u32;
        // SAFETY: a live instance; arrays hold the counts given.
        unsafe {
            assert_eq!(fmi3SetFloat64(c, &gain, 1, &13.0, 1), FMI3_OK);
            assert_eq!(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                FMI3_OK
            );
            assert_eq!(fmi3ExitInitializationMode(c), FMI3_OK);
            assert_eq!(step(c, 0.0, 0.5), FMI3_FATAL);
            assert_eq!(
                fmi3Reset(c),
                FMI3_ERROR,
                "after fmi3Fatal only fmi3FreeInstance"
            );
            fmi3FreeInstance(c);
        }
    }

    #[test]
    fn the_fmi2_exports_of_the_same_model_stand_beside() {
        // SAFETY: fmi2GetVersion takes nothing and returns a static string.
        let v = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
        assert_eq!(v.to_str().unwrap(), "2.0");
        // SAFETY: as above.
        let v = unsafe { std::ffi::CStr::from_ptr(fmi3GetVersion()) };
        assert_eq!(v.to_str().unwrap(), "3.0");
    }
}
