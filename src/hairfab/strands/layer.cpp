// placeholder TU so the layer library is never empty
namespace hairfab::strands_detail { int layer_anchor = 0; }
