// Hand-written IFC files for the reader and updater tests: a complete
// spatial skeleton (owner history, units, context, project > site >
// building > storey) in either schema, to which a test adds its elements
// entity by entity, so every coordinate in the file is known exactly.
#pragma once

#include <string>
#include <vector>

#include "core/bim/ifc_guid.h"

namespace asbuilt::bim::testing {

class IfcTestFile {
 public:
  // `length_unit`: an IFCSIUNIT / conversion text for LENGTHUNIT; site and
  // storey placements as IFC argument texts in those units.
  IfcTestFile(const std::string& schema, const std::string& length_unit, const std::string& site_point,
              const std::string& storey_point, const std::string& storey_x = "(1.,0.,0.)")
      : schema_(schema) {
    const int person = Add("IFCPERSON($,'Doe','J',$,$,$,$,$)");
    org_ = Add("IFCORGANIZATION($,'Org',$,$,$)");
    const int who = Add("IFCPERSONANDORGANIZATION(" + R(person) + "," + R(org_) + ",$)");
    const int app = Add("IFCAPPLICATION(" + R(org_) + ",'1','test','test')");
    owner = Add("IFCOWNERHISTORY(" + R(who) + "," + R(app) + ",$,.ADDED.,$,$,$,0)");
    const int length = Add(length_unit);
    const int angle = Add("IFCSIUNIT(*,.PLANEANGLEUNIT.,$,.RADIAN.)");
    const int units = Add("IFCUNITASSIGNMENT((" + R(length) + "," + R(angle) + "))");
    const int origin = Add("IFCAXIS2PLACEMENT3D(" + R(Add("IFCCARTESIANPOINT((0.,0.,0.))")) + ",$,$)");
    context = Add("IFCGEOMETRICREPRESENTATIONCONTEXT($,'Model',3,1.E-05," + R(origin) + ",$)");
    project = Add("IFCPROJECT(" + Guid() + "," + R(owner) + ",'P',$,$,$,$,(" + R(context) + ")," + R(units) + ")");
    const int site_place = Add("IFCLOCALPLACEMENT($," + R(Add("IFCAXIS2PLACEMENT3D(" + R(Add("IFCCARTESIANPOINT" + site_point)) + ",$,$)")) + ")");
    const int site = Add("IFCSITE(" + Guid() + "," + R(owner) + ",'Site',$,$," + R(site_place) + ",$,$,.ELEMENT.,$,$,$,$,$)");
    const int building_place = Add("IFCLOCALPLACEMENT(" + R(site_place) + "," + R(origin) + ")");
    const int building = Add("IFCBUILDING(" + Guid() + "," + R(owner) + ",'B',$,$," + R(building_place) + ",$,$,.ELEMENT.,$,$,$)");
    const int storey_axes = Add("IFCAXIS2PLACEMENT3D(" + R(Add("IFCCARTESIANPOINT" + storey_point)) + "," +
                                R(Add("IFCDIRECTION((0.,0.,1.))")) + "," + R(Add("IFCDIRECTION(" + storey_x + ")")) + ")");
    storey_placement = Add("IFCLOCALPLACEMENT(" + R(building_place) + "," + R(storey_axes) + ")");
    storey = Add("IFCBUILDINGSTOREY(" + Guid() + "," + R(owner) + ",'Storey',$,$," + R(storey_placement) + ",$,$,.ELEMENT.,0.)");
    Add("IFCRELAGGREGATES(" + Guid() + "," + R(owner) + ",$,$," + R(project) + ",(" + R(site) + "))");
    Add("IFCRELAGGREGATES(" + Guid() + "," + R(owner) + ",$,$," + R(site) + ",(" + R(building) + "))");
    Add("IFCRELAGGREGATES(" + Guid() + "," + R(owner) + ",$,$," + R(building) + ",(" + R(storey) + "))");
  }

  // Built by appending: GCC 12 -O3 warns falsely (-Wrestrict) on "lit" + std::to_string().
  static std::string R(int id) {
    std::string s = "#";
    s += std::to_string(id);
    return s;
  }
  std::string Guid() {
    std::string key = "test/";
    key += std::to_string(++guids_);
    std::string s = "'";
    s += DeterministicIfcGuid(key);
    s += "'";
    return s;
  }

  int Add(const std::string& entity) {
    lines_.push_back(entity);
    return static_cast<int>(lines_.size());
  }
  void Contain(int element) { contained_.push_back(element); }

  // A placement relative to the storey: location text, optional axes.
  int Placement(const std::string& point, const std::string& z = "", const std::string& x = "") {
    std::string axes = R(Add("IFCCARTESIANPOINT" + point));
    axes += z.empty() ? ",$" : "," + R(Add("IFCDIRECTION(" + z + ")"));
    axes += x.empty() ? ",$" : "," + R(Add("IFCDIRECTION(" + x + ")"));
    return Add("IFCLOCALPLACEMENT(" + R(storey_placement) + "," + R(Add("IFCAXIS2PLACEMENT3D(" + axes + ")")) + ")");
  }
  // IfcProductDefinitionShape with one Body of `items`.
  int Shape(const std::string& items, const std::string& type = "SweptSolid") {
    const int rep = Add("IFCSHAPEREPRESENTATION(" + R(context) + ",'Body','" + type + "',(" + items + "))");
    return Add("IFCPRODUCTDEFINITIONSHAPE($,$,(" + R(rep) + "))");
  }

  std::string Text() const {
    std::string t = "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
                    "FILE_NAME('test.ifc','2020-01-01T00:00:00',('t'),('t'),'t','t','t');\nFILE_SCHEMA(('" +
                    schema_ + "'));\nENDSEC;\nDATA;\n";
    for (size_t i = 0; i < lines_.size(); ++i) {
      t += R(static_cast<int>(i + 1));
      t += "=";
      t += lines_[i];
      t += ";\n";
    }
    if (!contained_.empty()) {
      std::string list;
      for (int e : contained_) {
        if (!list.empty()) list += ",";
        list += R(e);
      }
      t += R(static_cast<int>(lines_.size() + 1));
      t += "=IFCRELCONTAINEDINSPATIALSTRUCTURE('";
      t += DeterministicIfcGuid("test/containment");
      t += "',";
      t += R(owner);
      t += ",$,$,(";
      t += list;
      t += "),";
      t += R(storey);
      t += ");\n";
    }
    return t + "ENDSEC;\nEND-ISO-10303-21;\n";
  }

  int owner = 0, context = 0, project = 0, storey = 0, storey_placement = 0;

 private:
  std::string schema_;
  std::vector<std::string> lines_;
  std::vector<int> contained_;
  int org_ = 0;
  int guids_ = 0;
};

}  // namespace asbuilt::bim::testing
