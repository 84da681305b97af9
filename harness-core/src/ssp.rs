//! `TsdSystem.ssp`: an SSP 1.0 package (zip) of `SystemStructure.ssd` and both FMUs under
//! `resources/`. The system has two components, `bridge` (TsdBridge.fmu) and `processor`
//! (TsdProcessor.fmu); every processor input is connected to the bridge output of the same
//! name ([`coupling::connections`]); the bridge's `x_front` and every processor output are
//! connectors too, so importers that record connectors record them. Each component's
//! ParameterBinding holds an inline parameter set, both named [`PARAMETER_SET`], with the
//! values of one crossing: every
//! bridge parameter of the crossing and the processor's configuration for its sensors
//! ([`coupling::processor_parameters`]). Everything is generated from the two FMUs' model
//! descriptions and the crossing's [`Params`]; `cargo xtask fmu` packages the paper
//! scenario, `tsd ssp` any crossing.
//!
//! A road file (`road = file:PATH`) travels inside the package: it is checked as the model
//! checks it (readable, covering the crossing), copied into the bridge FMU's own `resources/`
//! as `resources/<file name>`, and the bridge's `road` parameter is bound to `file:<file
//! name>`, a relative path the FMU resolves in the resources directory the importer gives it
//! (`fmuResourceLocation`). No path of the machine that wrote the package is in it.

use crate::coupling::{self, ParamValue};
use crate::engine::{step_count, HarnessError};
use ::fmi2::description::escape;
use firmware_core::FilterVariant;
use fmi2::import::model_description::Causality;
use fmi2::import::{BaseType, ModelDescription};
use fmu::model::{Params, RoadKind};
use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::Path;

/// Component names in the SSD.
pub const BRIDGE: &str = "bridge";
pub const PROCESSOR: &str = "processor";
/// The name of the parameter set both components' bindings belong to (ecos applies a set by
/// name: `init(parameter_set="crossing")`).
pub const PARAMETER_SET: &str = "crossing";
/// The bridge output every importer should also record (the position axis of the figures).
const BRIDGE_POSITION: &str = "x_front";

/// What one FMU contributes: its file name inside `resources/`, model description, bytes.
pub struct FmuFile {
    pub file_name: String,
    pub model_description: ModelDescription,
    pub bytes: Vec<u8>,
}

impl FmuFile {
    /// This FMU with `bytes` added as `resources/<name>` (replacing an entry of that name);
    /// every other entry is copied as it is.
    pub fn with_resource(&self, name: &str, bytes: &[u8]) -> Result<FmuFile, HarnessError> {
        let err = |m: String| HarnessError::Runtime(format!("{}: {m}", self.file_name));
        let entry = format!("resources/{name}");
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&self.bytes))
            .map_err(|e| err(e.to_string()))?;
        let mut out = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        for i in 0..zip.len() {
            let file = zip.by_index_raw(i).map_err(|e| err(e.to_string()))?;
            if file.name() == entry {
                continue;
            }
            out.raw_copy_file(file).map_err(|e| err(e.to_string()))?;
        }
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default());
        out.start_file(entry.as_str(), options)
            .map_err(|e| err(e.to_string()))?;
        out.write_all(bytes).map_err(|e| err(e.to_string()))?;
        let bytes = out.finish().map_err(|e| err(e.to_string()))?.into_inner();
        Ok(FmuFile {
            file_name: self.file_name.clone(),
            model_description: self.model_description.clone(),
            bytes,
        })
    }

    /// Reads an .fmu and its modelDescription.xml.
    pub fn read(path: &Path) -> Result<FmuFile, HarnessError> {
        let err = |m: String| HarnessError::Usage(format!("{}: {m}", path.display()));
        let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read: {e}")))?;
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bytes))
            .map_err(|e| err(format!("not a zip archive: {e}")))?;
        let mut xml = String::new();
        zip.by_name("modelDescription.xml")
            .map_err(|_| err("no modelDescription.xml in the archive".into()))?
            .read_to_string(&mut xml)
            .map_err(|e| err(format!("modelDescription.xml: {e}")))?;
        let model_description = ModelDescription::parse(&xml).map_err(|e| err(e.to_string()))?;
        let file_name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| err("no file name".into()))?;
        Ok(FmuFile {
            file_name,
            model_description,
            bytes,
        })
    }
}

fn connector(s: &mut String, name: &str, kind: &str, ty: BaseType) {
    let _ = writeln!(
        s,
        "        <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{}/></ssd:Connector>",
        escape(name),
        ty.name()
    );
}

fn parameter_binding(s: &mut String, set_name: &str, values: &[(String, ParamValue)]) {
    s.push_str("      <ssd:ParameterBindings>\n        <ssd:ParameterBinding>\n");
    s.push_str("          <ssd:ParameterValues>\n");
    let _ = writeln!(
        s,
        "            <ssv:ParameterSet version=\"1.0\" name=\"{}\">",
        escape(set_name)
    );
    s.push_str("              <ssv:Parameters>\n");
    for (name, value) in values {
        let _ = writeln!(
            s,
            "                <ssv:Parameter name=\"{}\"><ssv:{} value=\"{}\"/></ssv:Parameter>",
            escape(name),
            coupling::value_type(value).name(),
            escape(&coupling::value_text(value))
        );
    }
    s.push_str("              </ssv:Parameters>\n            </ssv:ParameterSet>\n");
    s.push_str("          </ssd:ParameterValues>\n        </ssd:ParameterBinding>\n");
    s.push_str("      </ssd:ParameterBindings>\n");
}

/// The `SystemStructure.ssd` text for a crossing of `params` processed with `filter`.
pub fn ssd(
    bridge: &FmuFile,
    processor: &FmuFile,
    params: &Params,
    filter: FilterVariant,
) -> Result<String, HarnessError> {
    let (bmd, pmd) = (&bridge.model_description, &processor.model_description);
    let connections = coupling::connections(bmd, pmd)?;
    let bridge_values: Vec<(String, ParamValue)> = coupling::bridge_parameters(params)
        .into_iter()
        .filter(|(name, _)| bmd.variable(name).is_some())
        .map(|(n, v)| (n.to_string(), v))
        .collect();
    let processor_values = coupling::processor_parameters(pmd, params, filter)?;
    let position = bmd
        .require(BRIDGE_POSITION, BaseType::Real)
        .map_err(|e| HarnessError::Runtime(e.to_string()))?;
    let stop = step_count(params) as f64 * params.dt;

    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str(
        "<ssd:SystemStructureDescription \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
         version=\"1.0\" name=\"TsdSystem\">\n",
    );
    s.push_str(
        "  <ssd:System name=\"TsdSystem\" description=\"TsdBridge.fmu's sensor frames \
         processed by TsdProcessor.fmu (firmware-core), one frame per 1 ms step\">\n",
    );
    s.push_str("    <ssd:Elements>\n");
    for (name, fmu, connectors, values) in [
        (BRIDGE, bridge, true, &bridge_values),
        (PROCESSOR, processor, false, &processor_values),
    ] {
        let _ = writeln!(
            s,
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" \
             source=\"resources/{}\">",
            escape(&fmu.file_name)
        );
        s.push_str("      <ssd:Connectors>\n");
        if connectors {
            for c in &connections {
                connector(&mut s, &c.name, "output", c.base_type);
            }
            connector(&mut s, &position.name, "output", position.base_type);
        } else {
            for c in &connections {
                connector(&mut s, &c.name, "input", c.base_type);
            }
            for v in pmd
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
            {
                connector(&mut s, &v.name, "output", v.base_type);
            }
        }
        s.push_str("      </ssd:Connectors>\n");
        parameter_binding(&mut s, PARAMETER_SET, values);
        s.push_str("      </ssd:Component>\n");
    }
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for c in &connections {
        let n = escape(&c.name);
        let _ = writeln!(
            s,
            "      <ssd:Connection startElement=\"{BRIDGE}\" startConnector=\"{n}\" \
             endElement=\"{PROCESSOR}\" endConnector=\"{n}\"/>"
        );
    }
    s.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    let _ = writeln!(
        s,
        "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{}\"/>",
        coupling::real_text(stop)
    );
    s.push_str("</ssd:SystemStructureDescription>\n");
    Ok(s)
}

/// The bridge FMU and the crossing as packaged: for a road file, the file checked
/// ([`crate::engine::check_road`]) and carried in the bridge's `resources/`, the `road`
/// parameter naming it there (`file:<file name>`); otherwise both as given.
pub fn with_road(bridge: FmuFile, params: &Params) -> Result<(FmuFile, Params), HarnessError> {
    let RoadKind::File(path) = &params.road else {
        return Ok((bridge, params.clone()));
    };
    crate::engine::check_road(params)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            HarnessError::field("road", format!(" file:{}: no file name", path.display()))
        })?;
    let bytes = std::fs::read(path).map_err(|e| {
        HarnessError::Usage(format!("road file {}: cannot read: {e}", path.display()))
    })?;
    let bridge = bridge.with_resource(&name, &bytes)?;
    let params = Params {
        road: RoadKind::File(name.into()),
        ..params.clone()
    };
    Ok((bridge, params))
}

/// Writes the SSP package (`SystemStructure.ssd`, `resources/<bridge>.fmu`,
/// `resources/<processor>.fmu`) to `out`. `--bridge` and `--processor` given the wrong way
/// round are named as swapped ([`coupling::check_roles`]); a road file goes into the bridge
/// FMU ([`with_road`]).
pub fn write(
    bridge: &Path,
    processor: &Path,
    params: &Params,
    filter: FilterVariant,
    out: &Path,
) -> Result<(), HarnessError> {
    let (b, p) = (FmuFile::read(bridge)?, FmuFile::read(processor)?);
    coupling::check_roles(
        bridge,
        &b.model_description,
        processor,
        &p.model_description,
    )?;
    if b.file_name == p.file_name {
        return Err(HarnessError::Usage(format!(
            "the bridge and the processor FMU have the same file name {}",
            b.file_name
        )));
    }
    let (b, params) = with_road(b, params)?;
    let params = &params;
    let text = ssd(&b, &p, params, filter)?;
    let err = |e: String| HarnessError::Runtime(format!("{}: {e}", out.display()));
    let file = std::fs::File::create(out).map_err(|e| err(format!("cannot create: {e}")))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let entries = [
        ("SystemStructure.ssd".to_string(), text.as_bytes()),
        (format!("resources/{}", b.file_name), &b.bytes[..]),
        (format!("resources/{}", p.file_name), &p.bytes[..]),
    ];
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| err(format!("{name}: {e}")))?;
        zip.write_all(bytes)
            .map_err(|e| err(format!("{name}: {e}")))?;
    }
    zip.finish().map_err(|e| err(e.to_string()))?;
    Ok(())
}
