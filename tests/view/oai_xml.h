// An OAI-PMH reply parsed with libxml2 and read with XPath over the protocol's namespaces (prefixes oai, oai_dc,
// dc, xsi): what the OAI tests check replies with, structure rather than spelling.
#pragma once

#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>
#include <libxml/xpathInternals.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mw::testing {

inline constexpr const char* kOai = "http://www.openarchives.org/OAI/2.0/";
inline constexpr const char* kOaiDc = "http://www.openarchives.org/OAI/2.0/oai_dc/";
inline constexpr const char* kDc = "http://purl.org/dc/elements/1.1/";
inline constexpr const char* kXsi = "http://www.w3.org/2001/XMLSchema-instance";

// A reply parsed, with XPath over the protocol's namespaces (prefixes oai, oai_dc, dc, xsi).
class Xml {
 public:
  explicit Xml(const std::string& body)
      : doc_(xmlReadMemory(body.data(), static_cast<int>(body.size()), "reply.xml", nullptr, XML_PARSE_NONET),
             xmlFreeDoc) {
    if (!doc_) return;
    context_.reset(xmlXPathNewContext(doc_.get()));
    static constexpr std::pair<const char*, const char*> kPrefixes[] = {
        {"oai", kOai}, {"oai_dc", kOaiDc}, {"dc", kDc}, {"xsi", kXsi}};
    for (const auto& [prefix, uri] : kPrefixes) {
      xmlXPathRegisterNs(context_.get(), reinterpret_cast<const xmlChar*>(prefix),
                         reinterpret_cast<const xmlChar*>(uri));
    }
  }
  bool ok() const { return doc_ != nullptr; }
  xmlNode* root() const { return xmlDocGetRootElement(doc_.get()); }

  // The text of each node the expression selects (elements or attributes), in document order.
  std::vector<std::string> texts(const std::string& xpath) const {
    std::vector<std::string> out;
    for (xmlNode* node : nodes(xpath)) {
      xmlChar* content = xmlNodeGetContent(node);
      out.emplace_back(content != nullptr ? reinterpret_cast<const char*>(content) : "");
      xmlFree(content);
    }
    return out;
  }
  std::string text(const std::string& xpath) const {
    const std::vector<std::string> all = texts(xpath);
    EXPECT_EQ(all.size(), 1u) << xpath;
    return all.empty() ? "" : all.front();
  }
  size_t count(const std::string& xpath) const { return nodes(xpath).size(); }
  // The local names of the element children of each element the expression selects, concatenated.
  std::vector<std::string> child_names(const std::string& xpath) const {
    std::vector<std::string> out;
    for (xmlNode* node : nodes(xpath)) {
      for (xmlNode* child = node->children; child != nullptr; child = child->next) {
        if (child->type == XML_ELEMENT_NODE) out.emplace_back(reinterpret_cast<const char*>(child->name));
      }
    }
    return out;
  }
  // The attributes of the one element selected: local name -> value.
  std::map<std::string, std::string> attributes(const std::string& xpath) const {
    std::map<std::string, std::string> out;
    const std::vector<xmlNode*> found = nodes(xpath);
    EXPECT_EQ(found.size(), 1u) << xpath;
    if (found.empty()) return out;
    for (xmlAttr* attribute = found.front()->properties; attribute != nullptr; attribute = attribute->next) {
      xmlChar* value = xmlNodeGetContent(reinterpret_cast<xmlNode*>(attribute));
      out[reinterpret_cast<const char*>(attribute->name)] = reinterpret_cast<const char*>(value);
      xmlFree(value);
    }
    return out;
  }

 private:
  std::vector<xmlNode*> nodes(const std::string& xpath) const {
    std::vector<xmlNode*> out;
    if (!context_) return out;
    xmlXPathObject* result = xmlXPathEvalExpression(reinterpret_cast<const xmlChar*>(xpath.c_str()), context_.get());
    EXPECT_NE(result, nullptr) << "bad XPath " << xpath;
    if (result == nullptr) return out;
    if (result->type == XPATH_NODESET && result->nodesetval != nullptr) {
      for (int k = 0; k < result->nodesetval->nodeNr; ++k) out.push_back(result->nodesetval->nodeTab[k]);
    }
    xmlXPathFreeObject(result);
    return out;
  }
  std::unique_ptr<xmlDoc, void (*)(xmlDoc*)> doc_;
  std::unique_ptr<xmlXPathContext, void (*)(xmlXPathContext*)> context_{nullptr, xmlXPathFreeContext};
};

}  // namespace mw::testing
