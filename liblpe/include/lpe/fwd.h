// Forward declarations of liblpe's public types, for headers that only pass them around.
#pragma once

namespace lpe {

struct SourceSpan;
struct Diagnostic;
template <typename T>
class Expected;

struct Vertex;
class VertexKindTable;

struct Expression;
struct Node;

class Dfa;
class CompiledExpression;
class KindDfa;

class SignatureTrie;

}  // namespace lpe
